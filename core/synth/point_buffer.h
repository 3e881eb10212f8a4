// Per-chunk point storage for the parallel samplers: each worker fills its
// own buffer, and buffers are appended to the cloud in chunk order, so the
// output does not depend on how many threads ran.
#pragma once

#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/synth/scan_result.h"

namespace asbuilt::synth {

struct PointBuffer {
  std::vector<Eigen::Vector3f> positions, normals;
  std::vector<Rgb16> colors;
  std::vector<float> intensity;
  std::vector<int32_t> labels, object_ids, part_ids, station_ids;
  ScanStats stats;
};

struct ChannelRequest {
  bool normals = false, colors = false, intensity = false, part_ids = false, station_ids = false;
};

// Appends the buffers to `cloud` (whose origin is already set), enabling
// labels and object ids always and the other channels as requested.
void AppendBuffers(std::vector<PointBuffer>& buffers, const ChannelRequest& request, PointCloud& cloud,
                   ScanStats& total);

}  // namespace asbuilt::synth
