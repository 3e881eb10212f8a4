# bim_update step 3 and 4 (issue 7): per-point classes, DBSCAN instances and
# the pipes, ducts and fittings of a registered MEP ceiling scan.
asbuilt_module(bim_scan
  DEPS asbuilt::bim asbuilt::cloud asbuilt::common Eigen3::Eigen
  PRIVATE_DEPS asbuilt::segmentation asbuilt::fitting asbuilt::geometry asbuilt::catalog
  TEST_DEPS asbuilt::synth)
