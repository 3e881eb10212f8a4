# Benchmarks: AsBuilt beside PCL and Open3D on the same data, in one run.
# Not tests: they print numbers and ratios (docs/performance.md). Executables
# land in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_subdirectory(server_load)
find_package(PCL 1.13 QUIET COMPONENTS common io features kdtree search sample_consensus segmentation)
find_package(Open3D QUIET)
find_package(OpenMP QUIET)
if(NOT PCL_FOUND OR NOT Open3D_FOUND OR NOT OpenMP_CXX_FOUND)
  message(STATUS "bench: PCL, Open3D or OpenMP not found; benchmarks skipped")
  return()
endif()

# PCL and Open3D stay in the reference_*.cpp files; the rest of bench/ never
# sees them (reference_libraries.h, reference_cylinder.h are plain).
add_library(asbuilt_bench_references STATIC reference_pcl.cpp reference_pcl_cylinder.cpp reference_open3d.cpp
  reference_dbscan.cpp)
target_include_directories(asbuilt_bench_references PRIVATE "${PROJECT_SOURCE_DIR}" ${PCL_INCLUDE_DIRS})
target_compile_definitions(asbuilt_bench_references PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(asbuilt_bench_references PUBLIC Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES} Open3D::Open3D OpenMP::OpenMP_CXX)

# The benchmark data: scenes from the generator.
add_library(asbuilt_bench_scene STATIC bench_scene.cpp)
target_include_directories(asbuilt_bench_scene PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt_bench_scene PUBLIC asbuilt::cloud PRIVATE asbuilt::synth fmt::fmt)
asbuilt_warnings(asbuilt_bench_scene)

# The pick benchmarks' support: the fit_pipes job's chain, timed, and clicks
# on the generated scenes' truth pipes.
add_library(asbuilt_bench_picks STATIC fit_pipes_chain.cpp truth_picks.cpp)
target_include_directories(asbuilt_bench_picks PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(asbuilt_bench_picks PUBLIC asbuilt::fitting asbuilt::synth
  PRIVATE asbuilt::segmentation asbuilt::geometry asbuilt::catalog fmt::fmt)
asbuilt_warnings(asbuilt_bench_picks)

file(GLOB bench_mains CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(src IN LISTS bench_mains)
  get_filename_component(stem "${src}" NAME_WE)
  string(REGEX REPLACE "_bench$" "" stem "${stem}")
  string(REPLACE "_" "-" exe "asbuilt-bench-${stem}")
  add_executable(${exe} "${src}")
  target_link_libraries(${exe} PRIVATE asbuilt::core asbuilt_bench_scene asbuilt_bench_picks asbuilt_bench_references
    CLI11::CLI11 fmt::fmt)
  asbuilt_warnings(${exe})
endforeach()
