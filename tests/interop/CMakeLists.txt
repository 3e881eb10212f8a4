# Cross-checks of our PLY and PCD readers/writers against PCL and Open3D:
# files written by us are read by them and the other way round, and PCL's
# own test clouds are compared point by point. PCL/Open3D headers stay here.
find_package(PCL 1.13 REQUIRED COMPONENTS common io search segmentation)
find_package(Open3D REQUIRED)

file(GLOB interop_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
add_executable(asbuilt_interop_tests ${interop_sources})
target_include_directories(asbuilt_interop_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(asbuilt_interop_tests PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(asbuilt_interop_tests PRIVATE
  asbuilt::io_ply asbuilt::io_pcd asbuilt::segmentation asbuilt::synth ${PCL_LIBRARIES} Open3D::Open3D
  asbuilt_test_support GTest::gtest_main)
asbuilt_warnings(asbuilt_interop_tests)
gtest_discover_tests(asbuilt_interop_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS interop)
