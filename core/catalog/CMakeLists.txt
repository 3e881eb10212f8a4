asbuilt_module(catalog DEPS asbuilt::common PRIVATE_DEPS nlohmann_json::nlohmann_json)
