// Which detected cylinder pieces are one pipe. RANSAC finds a pipe in
// pieces when a column or a pipe in front shadows part of it, or when two
// candidates on the same pipe were both extracted with slightly different
// radii; such pieces are coaxial (axes parallel and close), of nearly the
// same radius and close along the axis, and become one cylinder refitted on
// their union (cylinder_detection.cpp), so one pipe never comes back as two
// cylinders of different radii. Neighbouring pipes of a rack have axes at
// least r1 + r2 + the clear gap apart, far beyond the tolerances here; a
// reducer changes the radius by more than the radius tolerance.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/fitting/cylinder.h"

namespace asbuilt {

struct CoaxialTolerance {
  double max_angle_deg = 2.0;           // between the axes
  double axis_distance_fraction = 0.5;  // of the smaller radius: each piece's mid point from the other's axis...
  double min_axis_distance_m = 0.005;   // ...but at least this
  double radius_fraction = 0.08;        // |r1 - r2| within this fraction of the larger radius...
  double min_radius_difference_m = 0.002;  // ...or within this
  double max_gap_m = 1.5;               // along the axis between the two extents
};

// a and b are finite pieces (start < end along their own directions).
bool SamePipe(const PipeSegment& a, const PipeSegment& b, const CoaxialTolerance& tolerance);

// Groups of indices into `pieces` that are one pipe: the connected
// components of SamePipe, each ascending, ordered by their first index.
std::vector<std::vector<size_t>> CoaxialGroups(std::span<const PipeSegment> pieces,
                                               const CoaxialTolerance& tolerance);

}  // namespace asbuilt
