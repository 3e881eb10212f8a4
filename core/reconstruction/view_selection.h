// Which photos each view is matched against in the multi-view stereo, from
// the sparse model: views that see many of the same points from a useful
// angle (COLMAP's criterion: shared points weighted by their triangulation
// angle, capped at a few degrees so near-duplicates do not win), and the
// depth range the view's sparse points span.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "core/reconstruction/colmap_model.h"

namespace asbuilt::reconstruction {

struct SourceViews {
  std::vector<uint32_t> sources;  // best first
  double min_depth = 0.0;         // of the view's sparse points, with a margin
  double max_depth = 0.0;
  size_t points = 0;              // sparse points the view sees
};

struct ViewSelectionOptions {
  size_t max_sources = 8;
  size_t min_shared_points = 10;
  double min_triangulation_deg = 1.0;  // pairs seeing a point at a smaller angle do not count it
  double full_weight_deg = 5.0;        // angles above this count fully
};

// Views without sources (or without sparse points in front) are left out.
std::map<uint32_t, SourceViews> SelectSourceViews(const ColmapModel& model, const ViewSelectionOptions& options);

}  // namespace asbuilt::reconstruction
