# Command-line tools, one folder each; the executables land in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
file(GLOB tool_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS tool_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()

# The tools as a user runs them (tests/cli/).
if(ASBUILT_BUILD_TESTS AND TARGET asbuilt-synth AND TARGET asbuilt-cloud)
  add_test(NAME cli.synth_and_cloud_tools
           COMMAND bash "${PROJECT_SOURCE_DIR}/tests/cli/synth_and_cloud_tools.sh"
                   $<TARGET_FILE:asbuilt-synth> $<TARGET_FILE:asbuilt-cloud>)
  set_tests_properties(cli.synth_and_cloud_tools PROPERTIES LABELS cli TIMEOUT 300)
endif()
