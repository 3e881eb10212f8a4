add_executable(asbuilt-synth asbuilt_synth_main.cpp synth_command.cpp uav_images_command.cpp)
target_include_directories(asbuilt-synth PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt-synth PRIVATE asbuilt::synth asbuilt::io CLI11::CLI11 spdlog::spdlog)
asbuilt_warnings(asbuilt-synth)
