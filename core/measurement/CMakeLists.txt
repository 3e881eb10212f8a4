asbuilt_module(measurement
  DEPS asbuilt::common asbuilt::cloud asbuilt::geometry asbuilt::segmentation
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  TEST_DEPS asbuilt::synth)
