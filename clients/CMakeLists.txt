# The clients of the AsBuilt API, one folder each (cli/: the `asbuilt`
# command; web/: the browser dashboard, built with node). Executables land in build/bin
# beside asbuiltd and the tools.
file(GLOB client_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS client_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
