// Column names of delimited-text point clouds and the mapping of columns to
// cloud attributes.
//
// Names are matched case-insensitively after trimming blanks, quotes and a
// leading "//": x y z (also "easting", "northing", "elevation"); nx ny nz
// ("normal_x", "normalx", ...); r g b ("red", "green", "blue"); intensity
// ("i", "int", "reflectance", "scalar_intensity"); label ("class",
// "classification"); object_id ("objectid", "instance"); curvature.
// "_" or an empty name skips the column. Any other name ("Scalar field",
// "deviation") becomes a float64 extra field under that name.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::io::text {

enum class ColumnRole {
  kX, kY, kZ, kNx, kNy, kNz, kR, kG, kB, kIntensity, kLabel, kObjectId, kCurvature,
  kExtra,  // a float64 extra field named `name`
  kSkip,
};

struct Column {
  ColumnRole role = ColumnRole::kSkip;
  std::string name;  // the canonical name ("x", "intensity") or the extra field's name
};

// The column a header name stands for.
Column ResolveColumnName(std::string_view name);
// Canonical name of a role ("x", "nx", "r", "intensity", ...).
std::string_view RoleName(ColumnRole role);

// Validates a mapping: x, y and z present once, every other role at most
// once, normals and colours complete (all three or none). `what` names the
// mapping's source in errors ("the header line", "ReadOptions::text.columns").
Status CheckColumns(const std::vector<Column>& columns, std::string_view what);

// "x,y,z,_,nx,ny,nz" -> columns (also split on blanks and semicolons).
std::vector<Column> ParseColumnList(std::string_view list);

// The mapping for a file without header: 3, 4, 6, 7 or 9 columns (see
// text_format.h); nullopt for other counts.
std::optional<std::vector<Column>> DefaultColumns(size_t count);

}  // namespace asbuilt::io::text
