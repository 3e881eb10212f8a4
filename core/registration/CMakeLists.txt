# Scan-to-design registration for bim_update (issue 7, method step 2):
# samples of the design's structure and MEP, FPFH features, global
# registration (our Fast Global Registration, or PCL's RANSAC with
# prerejection), then point-to-plane ICP on the structure. PCL stays private:
# only fpfh_features.cpp and ransac_prerejective.cpp include it.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features sample_consensus registration)
asbuilt_module(registration
  DEPS asbuilt::common asbuilt::cloud asbuilt::bim Eigen3::Eigen
  PRIVATE_DEPS asbuilt::geometry nanoflann::nanoflann fmt::fmt ${PCL_LIBRARIES}
  TEST_DEPS asbuilt::synth)
if(TARGET asbuilt_registration AND NOT "${PCL_INCLUDE_DIRS}" STREQUAL "")
  target_include_directories(asbuilt_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(asbuilt_registration PRIVATE ${PCL_DEFINITIONS})
endif()
# GCC 12 -O3 reports -Warray-bounds inside Eigen's umeyama (float, 3 x N),
# which PCL's SVD estimation instantiates in this file: a false positive on
# SSE loads of a 12-byte vector (see docs/bim-registration.md).
set_source_files_properties(ransac_prerejective.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
