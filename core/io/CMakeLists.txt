# io/base: buffered reader/writer and options; one folder per format; the
# files directly in io/ are the format-independent entry point (detection
# and dispatch), added once every format module exists.
add_subdirectory(base)
set(ASBUILT_IO_FORMATS "")
foreach(fmt ply pcd las text)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${fmt}/CMakeLists.txt")
    add_subdirectory(${fmt})
    list(APPEND ASBUILT_IO_FORMATS asbuilt::io_${fmt})
  endif()
endforeach()
file(GLOB io_entry CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(io_entry)
  asbuilt_module(io DEPS ${ASBUILT_IO_FORMATS})
else()
  add_library(asbuilt_io INTERFACE)
  add_library(asbuilt::io ALIAS asbuilt_io)
  target_link_libraries(asbuilt_io INTERFACE asbuilt::io_base ${ASBUILT_IO_FORMATS})
endif()
