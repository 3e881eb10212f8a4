# The job handlers built into the server: each reads its job's request and
# inputs, runs the core algorithm and stores artifacts (and, for preprocess,
# a new dataset). Only types whose algorithms exist are registered.
asbuilt_module(server_handlers
  DEPS asbuilt::server_jobs asbuilt::server_storage asbuilt::proto asbuilt::core asbuilt::server_inspect
  PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog)
