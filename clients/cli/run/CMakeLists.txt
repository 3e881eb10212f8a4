# `asbuilt run`: the same client code over an in-process server on a private
# data directory (needs the server's ServiceStack, server/app).
if(TARGET asbuilt::server_app)
  asbuilt_module(client_cli_run
    DEPS asbuilt::client_cli asbuilt::server_app
    PRIVATE_DEPS CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
endif()
