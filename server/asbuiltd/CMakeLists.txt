# asbuiltd, the job server binary. Lands in build/bin beside the tools.
add_executable(asbuiltd asbuiltd_main.cpp daemon.cpp token_command.cpp)
target_include_directories(asbuiltd PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuiltd PRIVATE asbuilt::server_app asbuilt::server_gateway asbuilt::server_api
                      asbuilt::server_storage CLI11::CLI11 spdlog::spdlog)
set_target_properties(asbuiltd PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
asbuilt_warnings(asbuiltd)
