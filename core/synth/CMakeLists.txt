asbuilt_module(synth DEPS asbuilt::cloud asbuilt::catalog PRIVATE_DEPS nlohmann_json::nlohmann_json asbuilt::io_base)
