asbuilt_module(io_base DEPS asbuilt::cloud)
