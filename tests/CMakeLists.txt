# Shared test helpers (temporary folders, the optional real-data folder).
add_library(asbuilt_test_support STATIC support/test_support.cpp)
target_include_directories(asbuilt_test_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt_test_support PUBLIC GTest::gtest)
asbuilt_warnings(asbuilt_test_support)

# Cross-checks against other implementations (PCL, Open3D) on the same files.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/interop/CMakeLists.txt")
  add_subdirectory(interop)
endif()

# Accuracy of algorithms against generated ground truth.
add_subdirectory(accuracy)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt")
  add_subdirectory(server)
endif()
