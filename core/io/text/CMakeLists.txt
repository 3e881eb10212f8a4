asbuilt_module(io_text DEPS asbuilt::io_base)
