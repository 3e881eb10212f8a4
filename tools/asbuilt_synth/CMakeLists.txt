add_executable(asbuilt-synth asbuilt_synth_main.cpp synth_command.cpp uav_images_command.cpp mep_ceiling_command.cpp)
target_include_directories(asbuilt-synth PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt-synth PRIVATE asbuilt::synth asbuilt::io CLI11::CLI11 spdlog::spdlog)
asbuilt_warnings(asbuilt-synth)

if(ASBUILT_BUILD_TESTS)
  add_test(NAME cli.synth_uav_images
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/uav_images_cli_test.sh" $<TARGET_FILE:asbuilt-synth>)
  set_tests_properties(cli.synth_uav_images PROPERTIES LABELS cli TIMEOUT 300)
  add_test(NAME cli.synth_mep_ceiling
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/mep_ceiling_cli_test.sh" $<TARGET_FILE:asbuilt-synth>)
  set_tests_properties(cli.synth_mep_ceiling PROPERTIES LABELS cli TIMEOUT 300)
endif()
