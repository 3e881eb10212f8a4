# The server load benchmark: needs only the server (no PCL/Open3D).
if(NOT TARGET asbuiltd)
  return()
endif()
add_executable(asbuilt-bench-server-load server_load_main.cpp
  "${PROJECT_SOURCE_DIR}/tests/server/load_driver.cpp" "${PROJECT_SOURCE_DIR}/tests/server/daemon_process.cpp"
  "${PROJECT_SOURCE_DIR}/tests/server/room_cloud.cpp")
target_include_directories(asbuilt-bench-server-load PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt-bench-server-load PRIVATE asbuilt::proto asbuilt::io asbuilt::cloud CLI11::CLI11 fmt::fmt)
add_dependencies(asbuilt-bench-server-load asbuiltd)
asbuilt_warnings(asbuilt-bench-server-load)
