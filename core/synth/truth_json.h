// The ground-truth file of a synthetic scene (schema "asbuilt.synth.truth",
// version 1), written next to the generated cloud. All coordinates global,
// metres; planes n . x + d = 0 with unit outward n.
//
// {
//   "schema": "asbuilt.synth.truth", "version": 1,
//   "scene": "pipe-rack", "seed": 42,
//   "origin": [x, y, z], "ground_z": z,
//   "classes": [{"label": 1, "name": "ground"}, ...],     // SynthClass table
//   "acquisition": {"kind": "tls"|"uav", "positions": [[x,y,z], ...],
//                   "noise_sigma_m": s, "points": n, "outlier_points": n,
//                   "mixed_pixel_points": n},               // optional
//   "objects": [{
//     "id": 3, "type": "pipe", "class": 4, "name": "L-01 pipe 1", "line": "L-01",
//     "material": "painted_steel", "points": 1234, "connected_to": [2, 4],
//     "bounds": {"min": [..], "max": [..]},
//     "cylinder": {"axis_point", "direction", "radius", "length", "standard", "nominal"},
//     "elbow": {"centre", "start_direction", "plane_normal", "bend_radius", "tube_radius",
//               "angle_rad", "start_point", "end_point", "standard", "nominal"},
//     "tee": {"run": <cylinder>, "branch": <cylinder>},
//     "reducer": {"axis_point", "direction", "length", "radius_start", "radius_end",
//                 "standard", "nominal_start", "nominal_end"},
//     "flange": {"axis_point", "direction", "outer_radius", "thickness", "pipe_radius",
//                "hub_radius", "hub_length", "standard", "nominal"},
//     "prism": {"base", "axis", "u_axis", "length", "section": [[u, v], ...]},
//     "faces": [{"id", "name", "normal", "d", "on_ground", "vertices": [[x,y,z], ...]}],
//     "edges": [{"faces": [a, b], "start", "end", "reentrant"}],
//     "corners": [{"faces": [a, b, c], "position", "reentrant"}]
//   }, ...]
// }
// Shape members ("cylinder" ... "prism") appear only where they apply;
// "faces"/"edges"/"corners" are always present (maybe empty). Readers must
// ignore unknown members, so later versions may add some. docs/synth.md has
// the meaning of every field.
#pragma once

#include <string>
#include <string_view>

#include "core/common/error.h"
#include "core/synth/ground_truth.h"

namespace asbuilt::synth {

inline constexpr std::string_view kTruthSchema = "asbuilt.synth.truth";
inline constexpr int kTruthVersion = 1;

std::string TruthToJson(const SceneTruth& truth);
// Atomic (temporary file + rename); kIoError names the file.
Status WriteTruthJson(const SceneTruth& truth, const std::string& path);

// kInvalidData names the source and the byte offset (syntax) or the member
// path, e.g. "truth.json: objects[2].faces[0].normal: expected 3 numbers".
Result<SceneTruth> ParseTruthJson(std::string_view text, std::string_view source_name);
// kNotFound / kIoError when the file cannot be read.
Result<SceneTruth> ReadTruthJson(const std::string& path);

}  // namespace asbuilt::synth
