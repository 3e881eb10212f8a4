// The terrestrial scan of the as-built MEP ceiling: stations on a jittered
// grid over the floor at about 1.5 m (clear of columns, the core and the
// clutter), a coarse probe scan to learn how many beams return, then the
// scan at the angular step that gives about the target number of points
// (range noise, grazing dropout, mixed pixels and ghost returns come from
// ScanTls), and finally the move into the scanner's own frame: yaw about the
// design origin plus an offset, so scan_to_design (global scan -> global
// design) is a rigid transform with a large translation.
#pragma once

#include <vector>

#include "core/bim/scan_class.h"
#include "core/common/progress.h"
#include "core/synth/mep_ceiling_scene.h"
#include "core/synth/mep_layout.h"
#include "core/synth/mep_scene_builder.h"
#include "core/synth/scan_result.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {

struct MepScan {
  PointCloud cloud;                      // scanner frame; labels = ScanClass values, object ids
  std::vector<bim::ScanClass> classes;   // per point
  std::vector<Eigen::Vector3d> stations; // design frame, global
  Eigen::Isometry3d scan_to_design = Eigen::Isometry3d::Identity();
  double step_deg = 0.0;
  ScanStats stats;
};

// Stations in the layout's local frame.
std::vector<Eigen::Vector3d> MepStations(const MepLayout& layout, int count, Rng& rng);

// The design-to-scanner transform of the options (global frames).
Eigen::Isometry3d MepDesignToScan(const MepCeilingOptions& options);

Result<MepScan> ScanMepScene(const Scene& scene, const MepLayout& layout, const MepSceneIds& ids,
                             const MepCeilingOptions& options, uint64_t seed, const Progress& progress);

}  // namespace asbuilt::synth
