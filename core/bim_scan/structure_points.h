// Which scan points lie on the design's structural elements (walls,
// columns, beams, slabs as oriented boxes): step 1 of ExtractMepComponents.
// The band around each box is measured, not assumed: the points within a
// coarse window of its faces give the median offset (what registration
// left) and the robust spread (noise) of the surface, and the band is
// |median| + 4 sigma, clamped to [1 cm, 5 cm] so that a pipe hung a few
// centimetres below a beam stays MEP.
#pragma once

#include <cstdint>
#include <vector>

#include "core/bim/design_model.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::bim_scan {

struct StructureBands {
  std::vector<uint8_t> on_structure;  // per scan point: 1 = structure
  std::vector<double> band_m;         // per structural element, as used
  size_t points = 0;                  // points marked
};

// Signed distance of a local point from an oriented box's surface (< 0
// inside). `centre` in the same local frame as p.
double BoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
                         const Eigen::Vector3d& half_extents);

// Non-finite points are never structure. kCancelled.
Result<StructureBands> MarkStructurePoints(const PointCloud& scan, const std::vector<bim::StructuralElement>& elements,
                                           const Progress& progress = {});

}  // namespace asbuilt::bim_scan
