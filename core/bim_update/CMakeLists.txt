# bim_update (issue 7): matching the scan's pipes, ducts and fittings to the
# design by geometry and topology, correcting them with the design's fitting
# dimensions, and the whole job's pipeline (registration, extraction,
# matching, correction, the updated IFC and the report).
asbuilt_module(bim_update
  DEPS asbuilt::common asbuilt::cloud asbuilt::bim Eigen3::Eigen
  PRIVATE_DEPS asbuilt::catalog)
