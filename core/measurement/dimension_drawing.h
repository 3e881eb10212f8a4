// The inspector's print-out of a measured component (issue 5 outputs):
// the wireframe in three views (plan, elevation along the component, end
// view) drawn to scale, each closed edge labelled with its length in mm in
// the view that shows it longest, open edges dashed and labelled ">= L",
// re-entrant edges in another colour, and a title block with the counts and
// the design check's summary. One drawing routine renders both the SVG and
// the PNG (cairo), so they always agree.
#pragma once

#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/measurement/dimensions.h"
#include "core/measurement/measurement_tree.h"

namespace asbuilt {

struct DrawingInfo {
  std::string title;               // "bent cap from scan.ply"
  std::vector<std::string> notes;  // extra lines for the title block (design summary, partial reasons)
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // tree's frame; the ground normal when known
};

// Writes an A3-landscape drawing (1587 x 1123 pt SVG, PNG at the same pixel
// size). kDegenerate for a tree without edges; kIoError naming the file.
Status WriteDimensionDrawing(const MeasurementTree& tree, const std::vector<Dimension>& dimensions,
                             const DrawingInfo& info, const std::string& svg_path, const std::string& png_path);

}  // namespace asbuilt
