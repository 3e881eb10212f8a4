// Deviations of the measured dimensions from a design's nominal ones, with
// pass/fail against a tolerance table (issue 5, step 4).
//
// The design is a JSON file of nominal dimensions:
//   {"component": "BC-1",
//    "dimensions": [
//      {"name": "length", "kind": "face_distance", "nominal": 21.5},
//      {"name": "top edge", "nominal": 21.5, "plus": 0.01, "minus": 0.01},
//      {"name": "ledge", "kind": "angle", "nominal": 270, "measured": "angle {3,5}"}]}
// kind is "edge_length" (the default), "face_distance" or "angle" (degrees;
// lengths in metres); plus/minus override the table; "measured" pins the
// measured dimension by name, otherwise the unmatched measured dimension of
// the same kind nearest the nominal is taken (closed edges and opposite
// faces only), if within 5 % of the nominal or 10 tolerances.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/measurement/dimensions.h"
#include "core/measurement/tolerance_table.h"

namespace asbuilt {

struct DesignDimension {
  std::string name;
  DimensionKind kind = DimensionKind::kEdgeLength;
  double nominal = 0.0;
  std::optional<double> plus, minus;
  std::string measured;  // "" = match by value
};

struct DesignDimensions {
  std::string component;
  std::vector<DesignDimension> dimensions;
};

// kInvalidData naming `source`, the byte offset of a syntax error or the
// entry and field at fault.
Result<DesignDimensions> ParseDesignDimensions(std::string_view json, std::string_view source);

struct DesignCheck {
  std::string name;
  DimensionKind kind = DimensionKind::kEdgeLength;
  double nominal = 0.0;
  bool found = false;          // a measured dimension was matched
  std::string measured_name;   // its name
  double measured = 0.0;
  double uncertainty = 0.0;
  double deviation = 0.0;      // measured - nominal
  double plus = 0.0, minus = 0.0;
  bool pass = false;           // found and -minus <= deviation <= plus
};

std::vector<DesignCheck> CheckAgainstDesign(const std::vector<Dimension>& measured, const DesignDimensions& design,
                                            const ToleranceTable& table);

}  // namespace asbuilt
