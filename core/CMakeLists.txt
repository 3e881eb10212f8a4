# The core library: algorithms on plain data, no server dependency.
# Each folder is one module (see cmake/AsBuiltModule.cmake).
add_subdirectory(common)
add_subdirectory(cloud)
add_subdirectory(io)
foreach(module geometry catalog synth image segmentation fitting measurement reconstruction cad bim registration bim_scan bim_update)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

# Everything at once, for tools and the server.
add_library(asbuilt_core INTERFACE)
add_library(asbuilt::core ALIAS asbuilt_core)
target_link_libraries(asbuilt_core INTERFACE asbuilt::common asbuilt::cloud asbuilt::io)
foreach(module geometry catalog synth image segmentation fitting measurement reconstruction cad bim registration bim_scan bim_update)
  if(TARGET asbuilt_${module})
    target_link_libraries(asbuilt_core INTERFACE asbuilt::${module})
  endif()
endforeach()
