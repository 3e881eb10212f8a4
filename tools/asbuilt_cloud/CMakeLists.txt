add_executable(asbuilt-cloud asbuilt_cloud_main.cpp cloud_commands.cpp)
target_include_directories(asbuilt-cloud PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt-cloud PRIVATE asbuilt::core CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
asbuilt_warnings(asbuilt-cloud)
