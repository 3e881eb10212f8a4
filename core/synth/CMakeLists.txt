# The photo sets (uav_image_set.cpp): GeographicLib for local ENU <-> WGS 84
# (its find module gives variables, not a target), libjpeg for the JPEGs;
# the tests read the EXIF back with core/image's reader and with libexiv2.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(JPEG REQUIRED)
find_package(exiv2 CONFIG REQUIRED)
asbuilt_module(synth DEPS asbuilt::cloud asbuilt::catalog asbuilt::bim
  PRIVATE_DEPS nlohmann_json::nlohmann_json asbuilt::io_base JPEG::JPEG ${GeographicLib_LIBRARIES}
  TEST_DEPS asbuilt::image exiv2lib JPEG::JPEG)
target_include_directories(asbuilt_synth SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
# The MEP ceiling tests read the generated design IFC back with web-ifc
# (tests/ifc_js, installed once into the build folder, as core/bim does).
if(TARGET asbuilt_synth_tests)
  target_link_libraries(asbuilt_synth_tests PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(asbuilt_synth_tests PRIVATE
    ASBUILT_IFC_JS_DIR="${PROJECT_SOURCE_DIR}/tests/ifc_js"
    ASBUILT_IFC_JS_CACHE="${PROJECT_BINARY_DIR}/ifc_js")
endif()
