// The truth file of a generated MEP ceiling (schema "asbuilt.synth.mep_ceiling",
// version 1), written next to design.ifc and scan.ply. Global coordinates,
// metres; design frame unless said otherwise.
//
// {
//   "schema": "asbuilt.synth.mep_ceiling", "version": 1, "units": "m", "seed": 7,
//   "origin": [x, y, z],                  // design origin (IFC placements are local to it)
//   "scan_origin": [x, y, z],             // the scan cloud's origin (scanner frame)
//   "scan_to_design": [[r00, r01, r02, tx], [..], [..], [0, 0, 0, 1]],  // row-major 4x4
//   "scan_step_deg": 0.4, "stations": [[x, y, z], ...],
//   "points": n, "class_points": {"other": n, "pipe": n, ..., "structure": n},
//   "status_counts": {"as_designed": n, "moved": n, "rerouted": n, "missing": n, "extra": n},
//   "components": [{
//     "guid": "..." | "",  "name", "kind": "pipe_segment" | "pipe_fitting" | "duct_segment" | "duct_fitting",
//     "fitting": "none" | "elbow" | "tee" | "reducer" | "other",
//     "status": "as_designed" | "moved" | "rerouted" | "missing" | "extra",
//     "section": {"shape": "round" | "rectangular", "radius", "width", "height"},
//     "section2": {...} | null,                 // tee branch / reducer small end
//     "design": {"start", "end"} | null,        // null for extras
//     "as_built": {"start", "end", "bend_radius", "ports": [{"position", "direction"}]},
//     "object_id": 17 | -1, "points": n         // scan object id and its point count
//   }, ...]                                     // design order, then extras
// }
// Fittings' start = end = their centre (elbows: where the port axes meet).
#pragma once

#include <string>

#include "core/common/error.h"
#include "core/synth/mep_ceiling_scene.h"

namespace asbuilt::synth {

inline constexpr const char* kMepTruthSchema = "asbuilt.synth.mep_ceiling";

std::string MepTruthToJson(const MepCeilingScene& scene, uint64_t seed, const Eigen::Vector3d& origin);
// Atomic (temporary + rename); kIoError names the file.
Status WriteMepTruthJson(const MepCeilingScene& scene, uint64_t seed, const Eigen::Vector3d& origin,
                         const std::string& path);

std::string_view MepStatusName(MepTruthStatus status);

}  // namespace asbuilt::synth
