cmake_minimum_required(VERSION 3.25)

# C is enabled on purpose: PCL's CMake config pulls in VTK, whose config
# wants MPI::MPI_C (see docs/build.md).
project(AsBuilt VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(ASBUILT_BUILD_TESTS "Build the tests" ON)
option(ASBUILT_BUILD_BENCH "Build the benchmarks (needs PCL and Open3D)" ON)
option(ASBUILT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(ASBUILT_WERROR "Treat warnings in our own code as errors" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(AsBuiltDependencies)
include(AsBuiltModule)

enable_testing()

# Developer builds may leave parts out, e.g. -DASBUILT_SKIP="clients;server/gateway".
set(ASBUILT_SKIP "" CACHE STRING "folders (relative to the repository root) not to build")

add_subdirectory(core)
# The API, the job server and the clients (issue 3 onwards).
foreach(dir proto server clients)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt" AND NOT dir IN_LIST ASBUILT_SKIP)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(tools)
if(ASBUILT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ASBUILT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
