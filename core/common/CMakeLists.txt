asbuilt_module(common DEPS spdlog::spdlog Threads::Threads)
