// A pipe rack in a plant room: floor, a back wall (and optionally a side
// wall), portal frames of I-section columns and beams, pipes sized from the
// catalog on one or two levels, running a few centimetres apart and close
// to the wall, with long-radius elbows (a drop to the floor), an equal tee
// with a riser, a concentric reducer, a weld-neck flange joint, pipe shoes
// where a pipe does not touch its beam, and floor clutter (cabinets, steel
// offcuts) between the scanners and the rack.
//
// Local frame: x along the rack, y towards the back wall, z up, floor at
// z = 0. Randomised by the seed: pipe sizes, gaps, fitting positions,
// clutter.
#pragma once

#include "core/catalog/pipe_catalog.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {

struct PipeRackOptions {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // global position of the local frame
  double length_m = 12.0;          // rack length along x, [3, 200]
  double bay_m = 6.0;              // portal frame spacing, [2, 20]
  int pipes = 5;                   // pipes on the first level, [1, 16]
  int levels = 1;                  // 1 or 2 (second level: smaller pipes 1.5 m higher)
  int walls = 1;                   // 0, 1 (back) or 2 (back and side)
  double height_m = 3.0;           // top of the first-level beams, [1, 30]
  double min_gap_m = 0.02;         // clear gap between neighbouring pipes
  double max_gap_m = 0.08;
  double wall_gap_m = 0.05;        // clear gap between the wall and the nearest pipe
  int clutter = 3;                 // cabinets / offcuts on the floor, [0, 50]
  std::string standard = "ASME B36.10M";  // which catalog standard the sizes come from
  const catalog::PipeCatalog* catalog = nullptr;  // nullptr: DefaultPipeCatalog()
};

// kInvalidArgument naming the parameter when an option is out of range.
Result<Scene> BuildPipeRack(const PipeRackOptions& options, uint64_t seed);

}  // namespace asbuilt::synth
