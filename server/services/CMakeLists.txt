# The gRPC services over the store: datasets (uploads), jobs, artifacts, and
# who is calling (API tokens). Dataset inspection is injected (UploadManager's
# DatasetInspector) so this module does not depend on every file format.
asbuilt_module(server_services DEPS asbuilt::proto asbuilt::server_api asbuilt::server_storage asbuilt::common
               PRIVATE_DEPS spdlog::spdlog)
