// What a simulated acquisition returns: the cloud (scene origin, local float
// offsets; labels and object ids always set), a record of the acquisition
// for the truth file, and counters.
#pragma once

#include <cstdint>

#include "core/cloud/point_cloud.h"
#include "core/synth/ground_truth.h"

namespace asbuilt::synth {

class Scene;

struct ScanStats {
  uint64_t rays = 0;             // tls: pulses fired; uav: surface samples drawn
  uint64_t points = 0;
  uint64_t no_return = 0;        // tls: sky, out of range; uav: seen by no camera
  uint64_t grazing_dropped = 0;  // tls: incidence too steep
  uint64_t mixed_pixels = 0;
  uint64_t outliers = 0;
  uint64_t footprint_rays = 0;   // tls: extra rays cast to resolve edge footprints
  double seconds = 0.0;
};

struct ScanResult {
  PointCloud cloud;
  AcquisitionTruth acquisition;
  ScanStats stats;
};

// Per-point channel names added on request.
inline constexpr const char* kPartIdField = "part_id";      // int32: 100 * surface + part, -1 for outliers
inline constexpr const char* kStationIdField = "station_id";  // int32: index of the TLS station

// scene.Truth() with per-object point counts from the cloud's object ids and
// the acquisition record.
SceneTruth TruthFor(const Scene& scene, const ScanResult& scan);

}  // namespace asbuilt::synth
