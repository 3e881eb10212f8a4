asbuilt_module(io_las DEPS asbuilt::io_base)
