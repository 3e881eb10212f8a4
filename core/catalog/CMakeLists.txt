asbuilt_module(catalog DEPS asbuilt::common)
