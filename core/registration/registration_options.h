// Validation of RegistrationOptions and the defaults their zeros stand for
// (internal to the registration module).
#pragma once

#include "core/common/error.h"
#include "core/registration/scan_registration.h"

namespace asbuilt::registration {

// The options with every 0 replaced (the feature voxel stays 0 when it is to
// be derived from the data; the radii and the global distance then follow it
// through ForFeatureVoxel).
struct ResolvedOptions {
  RegistrationOptions raw;
  int global_iterations = 0;
  double icp_max_distance = 0.3;
  int icp_max_iterations = 50;
  double icp_relative_rmse = 1e-6;
};

// kInvalidArgument naming the first absurd option.
Result<ResolvedOptions> ResolveOptions(const RegistrationOptions& options);

struct FeatureScale {
  double voxel = 0.0;
  double normal_radius = 0.0;
  double feature_radius = 0.0;
  double global_distance = 0.0;
};
FeatureScale ForFeatureVoxel(const RegistrationOptions& options, double voxel);

}  // namespace asbuilt::registration
