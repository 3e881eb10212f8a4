// Connectivity on a shape's surface, the bitmap step of the efficient
// RANSAC (Schnabel et al. 2007, sec. 4.4): the points compatible with a
// shape are unrolled to two surface parameters (a plane: two in-plane
// coordinates; a cylinder: the axis parameter and the arc length r phi,
// wrapping round), binned into square cells of `cell_m`, and cells that
// touch (8-neighbourhood) form one component. A shape then claims only one
// connected piece of surface, not every point of the cloud that happens to
// lie near its infinite extension (the coplanar top of a second beam, a
// collinear pipe on the far side of the rack).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/fitting/auto_primitives.h"
#include "core/fitting/cylinder.h"

namespace asbuilt {

// The component with the most points, as ascending indices (a subset of
// `points`); ties go to the component holding the smallest index. Empty
// for no points or cell_m <= 0.
std::vector<uint32_t> LargestCylinderComponent(std::span<const Eigen::Vector3f> positions,
                                               std::span<const uint32_t> points, const Cylinder& cylinder,
                                               double cell_m);
std::vector<uint32_t> LargestPlaneComponent(std::span<const Eigen::Vector3f> positions,
                                            std::span<const uint32_t> points, const AutoPlane& plane,
                                            double cell_m);

}  // namespace asbuilt
