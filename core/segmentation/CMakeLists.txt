asbuilt_module(segmentation DEPS asbuilt::common asbuilt::cloud asbuilt::geometry TEST_DEPS asbuilt::synth)
