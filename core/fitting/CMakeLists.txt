# Pipe fitting from seed picks (issue 4): local surface recognition, axis
# refinement, section circles, multi-pick cylinders, snapping, trimming.
# Ceres stays out of our headers (PRIVATE).
find_package(Ceres REQUIRED)
asbuilt_module(fitting
  DEPS asbuilt::common asbuilt::cloud asbuilt::geometry asbuilt::catalog
  PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json
  TEST_DEPS asbuilt::synth asbuilt::segmentation)
