# bim_update (issue 7): matching the scan's pipes, ducts and fittings to the
# design by geometry and topology, correcting them with the design's fitting
# dimensions, and the whole job's pipeline (registration, extraction,
# matching, correction, the updated IFC and the report).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
asbuilt_module(bim_update
  DEPS asbuilt::common asbuilt::cloud asbuilt::bim asbuilt::bim_scan asbuilt::registration Eigen3::Eigen
  PRIVATE_DEPS asbuilt::geometry asbuilt::catalog nlohmann_json::nlohmann_json PkgConfig::CAIRO spdlog::spdlog
  TEST_DEPS nlohmann_json::nlohmann_json asbuilt::synth)
