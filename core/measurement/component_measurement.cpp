#include "core/measurement/component_measurement.h"

#include <cmath>
#include <string>

namespace asbuilt {

PlaneFit PlaneInFrame(const PlaneFit& plane, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  PlaneFit p = plane;
  p.centroid = plane.centroid + (from - to);
  p.d = -p.normal.dot(p.centroid);
  return p;
}

Status ValidateMeasureOptions(const MeasureOptions& o) {
  if (Status s = ValidateDualSeedOptions(o.extraction); !s.ok()) return s;
  if (Status s = ValidatePlaneSegmentationOptions(o.planes); !s.ok()) return s;
  if (!(o.parallel_tolerance_deg > 0.0 && o.parallel_tolerance_deg <= 45.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "parallel_tolerance_deg must be in (0, 45]");
  }
  return Status::Ok();
}

Result<ComponentMeasurement> MeasureComponent(const PointCloud& site, const Eigen::Vector3d& ground_seed,
                                              const Eigen::Vector3d& component_seed, const MeasureOptions& options,
                                              const Progress& progress) {
  if (Status s = ValidateMeasureOptions(options); !s.ok()) return s.error();
  DualSeedOptions extraction = options.extraction;
  extraction.threads = options.threads;
  auto extracted = ExtractComponent(site, ground_seed, component_seed, extraction, progress.Sub(0.0, 0.3));
  if (!extracted.ok()) return extracted.error();
  const PlaneFit ground_global = PlaneInFrame(extracted->ground, site.origin(), Eigen::Vector3d::Zero());
  auto measured = MeasureComponentCloud(site.Gather(extracted->component), ground_global, options,
                                        progress.Sub(0.3, 1.0));
  if (!measured.ok()) return measured.error();
  measured->extraction = std::move(*extracted);
  return measured;
}

Result<ComponentMeasurement> MeasureComponentCloud(PointCloud component, const std::optional<PlaneFit>& ground_global,
                                                   const MeasureOptions& options, const Progress& progress) {
  if (Status s = ValidateMeasureOptions(options); !s.ok()) return s.error();
  if (component.empty()) return MakeError(ErrorCode::kInvalidData, "measure: the component has no points");
  if (Status s = component.Validate(); !s.ok()) return s.error();
  // A frame of its own, centred to the millimetre, keeps float offsets small.
  const Eigen::Vector3d centre = (component.GlobalBounds().center() * 1000.0).array().round() / 1000.0;
  component.SetOrigin(centre);
  ComponentMeasurement m;
  if (ground_global) m.ground = PlaneInFrame(*ground_global, Eigen::Vector3d::Zero(), centre);
  PlaneSegmentationOptions planes = options.planes;
  planes.threads = options.threads;
  auto seg = SegmentPlanes(component, planes, progress.Sub(0.0, 0.8));
  if (!seg.ok()) return seg.error();
  if (seg->planes.empty()) {
    return MakeError(ErrorCode::kDegenerate, "measure: no plane of at least " + std::to_string(planes.min_plane_points) +
                                                 " points in the component's " + std::to_string(component.size()) +
                                                 " points (" + std::to_string(seg->clutter_regions) +
                                                 " smaller regions are clutter)");
  }
  if (seg->planes.size() == 1) {
    return MakeError(ErrorCode::kDegenerate, "measure: only one plane (" + std::to_string(seg->planes[0].points.size()) +
                                                 " points) in the component: no edge, corner or face distance to measure");
  }
  auto tree = BuildMeasurementTree(component, *seg, options.tree);
  if (!tree.ok()) return tree.error();
  if (!progress.Update("measurement tree", 0.9)) return MakeError(ErrorCode::kCancelled, "measure: cancelled");
  DimensionOptions dims;
  dims.parallel_tolerance_deg = options.parallel_tolerance_deg;
  dims.ground = m.ground;
  m.dimensions = ComputeDimensions(*tree, dims);
  m.tree = std::move(*tree);
  m.segmentation = std::move(*seg);
  m.component = std::move(component);
  progress.Update("measure", 1.0);
  return m;
}

}  // namespace asbuilt
