# The gRPC face of the server: service implementations, the mapping of core
# error codes to gRPC/HTTP status, request validation, listen addresses.
asbuilt_module(server_api DEPS asbuilt::proto asbuilt::common)
# Only version.cpp sees the version, so a version bump rebuilds one file.
set_source_files_properties(version.cpp PROPERTIES
  COMPILE_DEFINITIONS "ASBUILT_VERSION=\"${PROJECT_VERSION}\"")
