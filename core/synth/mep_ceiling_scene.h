// A floor's MEP ceiling for bim_update: the as-designed model (written as an
// IFC4 file with ports and connections), an as-built variant with realistic
// deviations, and a terrestrial scan of the as-built ceiling from several
// stations, with truth for every component and every point.
//
// Design: a rectangular floor (columns on a grid, perimeter walls, beams
// under the slab) with round pipe runs (elbows, tees, reducers) and
// rectangular duct runs (elbows, tees) hung below the slab on hangers.
// As built: runs shifted by 2-15 cm, one run rerouted (an extra offset
// with two vertical elbows), one design segment missing, one extra segment
// not in the design. The scan sees the as-built ceiling in its own scanner
// frame: the truth transform scan_to_design takes scan points into the
// design's (global) frame.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bim/design_model.h"
#include "core/bim/scan_class.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::synth {

struct MepCeilingOptions {
  Eigen::Vector3d origin = Eigen::Vector3d(500000.0, 4000000.0, 100.0);  // design global offset
  double width_m = 24.0;        // floor extent along x, [6, 200]
  double depth_m = 16.0;        // floor extent along y, [6, 200]
  double storey_height_m = 4.0; // floor to slab soffit, [2.5, 10]
  int components = 120;         // target number of MEP components (segments + fittings), [10, 400]
  double min_shift_m = 0.02;    // as-built shifts of moved runs, [0, 1]
  double max_shift_m = 0.15;
  bool reroute = true;          // one run rerouted with two vertical elbows
  bool missing = true;          // one design segment not installed
  bool extra = true;            // one installed segment not in the design
  int stations = 6;             // scanner stations, [1, 100]
  double noise_m = 0.002;       // range noise sigma, [0, 0.05]
  int64_t target_points = 2'000'000;  // total scan points, approximate, [1e4, 1e8]
  double outlier_fraction = 0.002;    // random returns
  // Scanner frame relative to the design: yaw about z and a translation
  // (the unregistered scan). The scan's points are global in the scanner's
  // frame: scanner_origin + local.
  double scan_yaw_deg = 7.0;
  Eigen::Vector3d scan_offset = Eigen::Vector3d(3.2, -1.7, 0.4);
};

enum class MepTruthStatus : uint8_t {
  kAsDesigned,  // installed where designed (within noise)
  kMoved,       // installed, shifted
  kRerouted,    // installed along a different path (rerouted run)
  kMissing,     // in the design, not installed (no points)
  kExtra,       // installed, not in the design (no GUID)
};

struct MepTruthComponent {
  std::string guid;                   // design GlobalId; empty for kExtra
  bim::DesignKind kind = bim::DesignKind::kPipeSegment;
  bim::FittingKind fitting = bim::FittingKind::kNone;
  MepTruthStatus status = MepTruthStatus::kAsDesigned;
  bim::DesignSection section;
  Eigen::Vector3d design_start = Eigen::Vector3d::Zero();   // design frame, global; NaN for kExtra
  Eigen::Vector3d design_end = Eigen::Vector3d::Zero();
  Eigen::Vector3d as_built_start = Eigen::Vector3d::Zero(); // design frame, global
  Eigen::Vector3d as_built_end = Eigen::Vector3d::Zero();
  int32_t object_id = -1;             // the scan's object id of its points; -1 when missing
  // The full as-built geometry (sections, ports, bend radius; frame and
  // conventions of bim/mep_component_geometry.h), from which its surfaces
  // were built; for kMissing the design component (nothing was built).
  bim::DesignComponent as_built;
};

struct MepCeilingScene {
  std::string design_ifc;                 // IFC4 text of the design
  bim::DesignModel design;                // what a correct reader gives for design_ifc
  std::vector<MepTruthComponent> truth;   // design components, then extra ones
  PointCloud scan;                        // scanner frame; object_ids = MepTruthComponent::object_id
  std::vector<bim::ScanClass> point_class;  // truth class per scan point
  Eigen::Isometry3d scan_to_design = Eigen::Isometry3d::Identity();  // global scan -> global design
  std::vector<Eigen::Vector3d> stations;  // scanner positions, design frame (global)
  double scan_step_deg = 0.0;             // the scanner's angular step that gave about target_points
};

// kInvalidArgument naming the option when one is out of range; kCancelled.
Result<MepCeilingScene> BuildMepCeilingScene(const MepCeilingOptions& options, uint64_t seed,
                                             const Progress& progress = {});

}  // namespace asbuilt::synth
