// The asbuilt-synth command: build a scene, acquire it, write the cloud and
// the truth file, print a summary.
#pragma once

#include <cstdint>
#include <string>

#include "core/common/error.h"

namespace asbuilt::tools {

struct SynthArgs {
  std::string scene = "pipe-rack";  // pipe-rack | precast
  std::string scanner = "tls";      // tls | uav
  uint64_t seed = 1;
  std::string out;                  // cloud file; format by extension
  std::string truth;                // truth JSON, optional
  std::string origin = "0,0,0";     // x,y,z of the local frame, global metres
  int stations = 0;                 // 0: the scene's defaults
  double step_deg = 0.2;
  double range_noise_mm = 2.0;
  double noise_mm = 5.0;
  double density = 1000.0;
  double outliers = -1.0;           // < 0: the scanner's default
  // Scene knobs.
  int pipes = 5, levels = 1, walls = 1, beams = 2, bent_caps = 2;
  double length_m = 12.0;
  std::string standard = "ASME B36.10M";
  // Channels.
  bool normals = false, part_ids = false, colors = false;
  int threads = 0;
};

Status RunSynth(const SynthArgs& args);

}  // namespace asbuilt::tools
