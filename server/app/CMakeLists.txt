# One server process's parts assembled: data directory, store, blobs, upload
# staging, handlers, scheduler, services, RPC metrics (app::ServiceStack).
asbuilt_module(server_app
  DEPS asbuilt::server_services asbuilt::server_jobs asbuilt::server_storage asbuilt::server_api asbuilt::proto
       asbuilt::common
  PRIVATE_DEPS asbuilt::server_handlers asbuilt::server_inspect asbuilt::server_views spdlog::spdlog
  TEST_DEPS asbuilt::io asbuilt::cloud)
