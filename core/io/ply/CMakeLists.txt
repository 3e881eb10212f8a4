asbuilt_module(io_ply DEPS asbuilt::io_base)
