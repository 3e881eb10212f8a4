// Points with normals on the surfaces of a design model, for registering a
// scan to it: the structural elements (walls, columns, beams, slabs as
// oriented boxes) and, separately, the MEP components (round segments as
// cylinders, rectangular ones as open boxes, fittings as stubs from their
// centre to each port).
//
// Samples are computed in double in a local frame (global - origin) and
// stored as the PointCloud's float offsets from that double origin, so a
// georeferenced design (x = 500 000 m) keeps sub-millimetre positions.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/bim/design_model.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"

namespace asbuilt::registration {

struct DesignSamplingOptions {
  double spacing = 0.05;  // m between neighbouring samples on a surface, [0.001, 10]
  // The cloud's origin (global). Default: the centre of the structure's
  // bounds (of the components' when there is no structure).
  std::optional<Eigen::Vector3d> origin;
  // Structure only: a face point inside another element (grown by this
  // margin) is hidden (wall ends against columns, a beam's top under the
  // slab) and left out. < 0 = half the spacing.
  double contact_margin = -1.0;
  size_t max_points = 50'000'000;  // kResourceExhausted beyond this
};

// Box faces of design.structure, outward normals; object_ids = index into
// design.structure, labels = StructureKind. kInvalidArgument for a bad
// option, kInvalidData naming an element with non-finite or negative sizes,
// kResourceExhausted when the spacing would give more than max_points.
// An empty structure gives an empty cloud.
Result<PointCloud> SampleStructure(const bim::DesignModel& design, const DesignSamplingOptions& options);

// Surfaces of design.components; object_ids = index into design.components,
// labels = DesignKind. Components without a usable section (unknown shape,
// zero size) are left out.
Result<PointCloud> SampleMepComponents(const bim::DesignModel& design,
                                       const DesignSamplingOptions& options);

// The default origin described above (NaN-free; zero for an empty design).
Eigen::Vector3d DefaultDesignOrigin(const bim::DesignModel& design);

}  // namespace asbuilt::registration
