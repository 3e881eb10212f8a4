# What the server reads from an uploaded file before it lists the dataset
# (DatasetMetadata): clouds through core/io, image archives through
# core/image, IFC by a streaming STEP-21 scan, pipe catalogs through
# core/catalog. The tests build tar/zip archives with libarchive.
find_package(LibArchive REQUIRED)
asbuilt_module(server_inspect
  DEPS asbuilt::proto asbuilt::common asbuilt::io asbuilt::geometry asbuilt::catalog
       asbuilt::image asbuilt::server_storage
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  TEST_DEPS LibArchive::LibArchive)
