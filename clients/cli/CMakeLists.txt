# The `asbuilt` command-line client. The reusable logic (flag-to-protobuf
# mapping, upload/download with resume, job watching, output) is the library
# asbuilt_client_cli with its unit tests; run/ adds `asbuilt run` over the
# in-process server; main/ is the thin executable.
asbuilt_module(client_cli
  DEPS asbuilt::proto asbuilt::common asbuilt::server_storage
  PRIVATE_DEPS CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog
  TEST_DEPS asbuilt::image)

add_subdirectory(run)

add_executable(asbuilt main/asbuilt_main.cpp)
target_include_directories(asbuilt PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt PRIVATE asbuilt::client_cli asbuilt::server_api CLI11::CLI11 spdlog::spdlog)
if(TARGET asbuilt::client_cli_run)
  target_link_libraries(asbuilt PRIVATE asbuilt::client_cli_run)
  target_compile_definitions(asbuilt PRIVATE ASBUILT_CLI_WITH_RUN=1)
endif()
set_target_properties(asbuilt PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
asbuilt_warnings(asbuilt)

# The client as a user runs it, against a real asbuiltd on an ephemeral port
# (tests/cli/asbuilt_client.sh). asbuilt-synth (tools/) makes its clouds; the
# tools folder is added after this one, hence the generator expression.
if(ASBUILT_BUILD_TESTS AND TARGET asbuiltd)
  add_test(NAME cli.asbuilt_client
           COMMAND bash "${PROJECT_SOURCE_DIR}/tests/cli/asbuilt_client.sh"
                   $<TARGET_FILE:asbuilt> $<TARGET_FILE:asbuiltd> $<TARGET_FILE:asbuilt-synth>)
  set_tests_properties(cli.asbuilt_client PROPERTIES LABELS cli TIMEOUT 600)
endif()
