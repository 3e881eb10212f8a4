// The check every geometry entry point runs first: NaN/Inf positions would
// silently poison k-d trees and fits.
#pragma once

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"

namespace asbuilt {

// kInvalidData naming the first non-finite point and the operation.
Status RequireFinitePositions(const PointCloud& cloud, std::string_view operation);

}  // namespace asbuilt
