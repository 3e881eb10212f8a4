# Third-party libraries of the core and tools. Heavy ones (PCL, Open3D, VTK)
# are found only where they are used (bench/) so that the core stays light.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

if(ASBUILT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
