# Level-of-detail views of point-cloud datasets for viewers (the dashboard):
# the octree of subsampled tiles (view_lod), its cache file in the store's
# derived-data cache (view_lod_file, view_cache) and asbuilt.v1.ViewService.
asbuilt_module(server_views
  DEPS asbuilt::proto asbuilt::server_services asbuilt::server_storage asbuilt::server_api asbuilt::cloud
       asbuilt::common
  PRIVATE_DEPS asbuilt::io spdlog::spdlog
  TEST_DEPS asbuilt::io)
