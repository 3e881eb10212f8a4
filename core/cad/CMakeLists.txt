# CAD output (STEP through OpenCASCADE). OCCT headers stay inside the .cpp
# files: our headers take plain structs, so users of this module never pay
# OCCT's compile time. find_package without a version: 7.6's config rejects
# a request such as 7.6.3 (see shared/notes/debian12-build-notes.md).
find_package(OpenCASCADE REQUIRED)
if(OpenCASCADE_VERSION VERSION_LESS 7.6)
  message(FATAL_ERROR "core/cad needs OpenCASCADE 7.6 or newer, found ${OpenCASCADE_VERSION}")
endif()

# Toolkits by bare name (OCCT's imported targets); each is used:
# TKPrim/TKTopAlgo build the solids, TKSTEP/TKXSBase/TKXDESTEP write and read
# STEP with names, TKLCAF/TKCAF/TKXCAF hold the named XCAF document.
asbuilt_module(cad
  DEPS asbuilt::common asbuilt::cloud Eigen3::Eigen
  PRIVATE_DEPS TKernel TKMath TKG3d TKGeomBase TKBRep TKTopAlgo TKPrim
               TKXSBase TKSTEP TKXDESTEP TKLCAF TKCAF TKXCAF
  TEST_DEPS asbuilt::io)
# OCCT's imported targets carry no include path; SYSTEM keeps its warnings
# (deprecated std::iterator) out of our -Werror build.
target_include_directories(asbuilt_cad SYSTEM PRIVATE "${OpenCASCADE_INCLUDE_DIR}")
