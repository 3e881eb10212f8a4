# BIM output: IFC4 (ISO 10303-21) written by hand, no IFC library (see
# docs/cad-bim-output.md for why). Tests read the files back with web-ifc
# from npm (tests/ifc_js), installed once into the build folder.
asbuilt_module(bim
  DEPS asbuilt::common Eigen3::Eigen
  PRIVATE_DEPS asbuilt::io_base
  TEST_DEPS nlohmann_json::nlohmann_json)
if(TARGET asbuilt_bim_tests)
  target_compile_definitions(asbuilt_bim_tests PRIVATE
    ASBUILT_IFC_JS_DIR="${PROJECT_SOURCE_DIR}/tests/ifc_js"
    ASBUILT_IFC_JS_CACHE="${PROJECT_BINARY_DIR}/ifc_js")
endif()
