# The job server: one folder per part (storage, api, jobs, gateway, asbuiltd).
file(GLOB server_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS server_dirs)
  file(RELATIVE_PATH part "${PROJECT_SOURCE_DIR}" "${dir}")
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt" AND NOT part IN_LIST ASBUILT_SKIP)
    add_subdirectory("${dir}")
  endif()
endforeach()
