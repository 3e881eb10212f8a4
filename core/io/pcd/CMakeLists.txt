asbuilt_module(io_pcd DEPS asbuilt::io_base)
