# The core library: algorithms on plain data, no server dependency.
# Each folder is one module (see cmake/AsBuiltModule.cmake).
add_subdirectory(common)
add_subdirectory(cloud)
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(catalog)
add_subdirectory(synth)

# Everything at once, for tools and the server.
add_library(asbuilt_core INTERFACE)
add_library(asbuilt::core ALIAS asbuilt_core)
target_link_libraries(asbuilt_core INTERFACE
  asbuilt::common asbuilt::cloud asbuilt::io asbuilt::geometry asbuilt::catalog asbuilt::synth)
