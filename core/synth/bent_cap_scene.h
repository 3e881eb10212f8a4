// A bent cap like the one measured in the paper (seed 001, section 3:
// about 21.5 m x 2.5 m): an inverted-T section whose stem tapers (a
// trapezoid) above corbel ledges on both sides, so two edges and four
// corners are re-entrant; rebar stubs project from the top; it rests on the
// ground (bottom face unseen) beside a precast girder, the clutter a yard
// cloud has. The truth (faces, edges, corners, re-entrant flags) is the
// prism's (prism_object.h); precast_truth_edges.h derives what a cloud sees.
#pragma once

#include "core/synth/scene.h"

namespace asbuilt::synth {

struct BentCapSceneOptions {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double length_m = 21.5;        // [2, 60]
  double base_width_m = 2.5;     // at the ledges; [0.5, 10]
  double ledge_height_m = 0.6;   // corbel ledge above the ground; (0, height)
  double stem_bottom_m = 1.7;    // stem width at the ledges; < base width
  double stem_top_m = 1.5;       // at the top; (0, stem_bottom]
  double height_m = 2.0;
  double yaw_deg = 7.0;          // of the long axis from +x
  bool rebar = true;
  bool girder = true;            // a trapezoid girder 3 m beside the cap
};

// Object 0 is the ground, object 1 the cap; then rebar (connected to the
// cap) and the girder. Ground z = 0 in the local frame. kInvalidArgument
// for options out of range.
Result<Scene> BuildBentCapScene(const BentCapSceneOptions& options, uint64_t seed);

}  // namespace asbuilt::synth
