#include "core/io/text/text_columns.h"
#include "core/common/ascii_text.h"

#include <array>
#include <cctype>
#include <utility>

namespace asbuilt::io::text {

namespace {

std::string Normalize(std::string_view name) {
  auto blank = [](char c) { return std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\''; };
  while (!name.empty() && blank(name.front())) name.remove_prefix(1);
  while (!name.empty() && blank(name.back())) name.remove_suffix(1);
  if (name.starts_with("//")) name.remove_prefix(2);
  while (!name.empty() && blank(name.front())) name.remove_prefix(1);
  return std::string(name);
}

struct Alias {
  std::string_view name;
  ColumnRole role;
};

constexpr Alias kAliases[] = {
    {"x", ColumnRole::kX}, {"easting", ColumnRole::kX}, {"pos_x", ColumnRole::kX},
    {"y", ColumnRole::kY}, {"northing", ColumnRole::kY}, {"pos_y", ColumnRole::kY},
    {"z", ColumnRole::kZ}, {"elevation", ColumnRole::kZ}, {"pos_z", ColumnRole::kZ},
    {"nx", ColumnRole::kNx}, {"normal_x", ColumnRole::kNx}, {"normalx", ColumnRole::kNx},
    {"n_x", ColumnRole::kNx},
    {"ny", ColumnRole::kNy}, {"normal_y", ColumnRole::kNy}, {"normaly", ColumnRole::kNy},
    {"n_y", ColumnRole::kNy},
    {"nz", ColumnRole::kNz}, {"normal_z", ColumnRole::kNz}, {"normalz", ColumnRole::kNz},
    {"n_z", ColumnRole::kNz},
    {"r", ColumnRole::kR}, {"red", ColumnRole::kR},
    {"g", ColumnRole::kG}, {"green", ColumnRole::kG},
    {"b", ColumnRole::kB}, {"blue", ColumnRole::kB},
    {"intensity", ColumnRole::kIntensity}, {"i", ColumnRole::kIntensity},
    {"int", ColumnRole::kIntensity}, {"reflectance", ColumnRole::kIntensity},
    {"scalar_intensity", ColumnRole::kIntensity},
    {"label", ColumnRole::kLabel}, {"class", ColumnRole::kLabel},
    {"classification", ColumnRole::kLabel},
    {"object_id", ColumnRole::kObjectId}, {"objectid", ColumnRole::kObjectId},
    {"instance", ColumnRole::kObjectId},
    {"curvature", ColumnRole::kCurvature},
    {"_", ColumnRole::kSkip},
};

}  // namespace

Column ResolveColumnName(std::string_view raw) {
  const std::string name = Normalize(raw);
  if (name.empty()) return {ColumnRole::kSkip, ""};
  const std::string lower = AsciiLower(name);
  for (const auto& a : kAliases) {
    if (a.name == lower) {
      return {a.role, a.role == ColumnRole::kSkip ? "_" : std::string(RoleName(a.role))};
    }
  }
  return {ColumnRole::kExtra, name};
}

std::string_view RoleName(ColumnRole role) {
  switch (role) {
    case ColumnRole::kX: return "x";
    case ColumnRole::kY: return "y";
    case ColumnRole::kZ: return "z";
    case ColumnRole::kNx: return "nx";
    case ColumnRole::kNy: return "ny";
    case ColumnRole::kNz: return "nz";
    case ColumnRole::kR: return "r";
    case ColumnRole::kG: return "g";
    case ColumnRole::kB: return "b";
    case ColumnRole::kIntensity: return "intensity";
    case ColumnRole::kLabel: return "label";
    case ColumnRole::kObjectId: return "object_id";
    case ColumnRole::kCurvature: return "curvature";
    case ColumnRole::kExtra: return "extra";
    case ColumnRole::kSkip: return "_";
  }
  return "_";
}

Status CheckColumns(const std::vector<Column>& columns, std::string_view what) {
  std::array<int, static_cast<size_t>(ColumnRole::kSkip) + 1> count{};
  for (const auto& c : columns) ++count[static_cast<size_t>(c.role)];
  auto n = [&](ColumnRole r) { return count[static_cast<size_t>(r)]; };
  for (ColumnRole r : {ColumnRole::kX, ColumnRole::kY, ColumnRole::kZ}) {
    if (n(r) != 1) {
      return MakeError(ErrorCode::kInvalidArgument,
                       std::string(what) + " must name column " + std::string(RoleName(r)) +
                           " exactly once (it names it " + std::to_string(n(r)) + " times)");
    }
  }
  for (size_t r = 0; r < static_cast<size_t>(ColumnRole::kExtra); ++r) {
    if (count[r] > 1) {
      return MakeError(ErrorCode::kInvalidArgument,
                       std::string(what) + " names column " +
                           std::string(RoleName(static_cast<ColumnRole>(r))) + " twice");
    }
  }
  const int normals = n(ColumnRole::kNx) + n(ColumnRole::kNy) + n(ColumnRole::kNz);
  const int colours = n(ColumnRole::kR) + n(ColumnRole::kG) + n(ColumnRole::kB);
  if (normals != 0 && normals != 3) {
    return MakeError(ErrorCode::kInvalidArgument, std::string(what) + " names only some of nx, ny, nz");
  }
  if (colours != 0 && colours != 3) {
    return MakeError(ErrorCode::kInvalidArgument, std::string(what) + " names only some of r, g, b");
  }
  for (size_t i = 0; i < columns.size(); ++i) {
    for (size_t j = i + 1; j < columns.size(); ++j) {
      if (columns[i].role == ColumnRole::kExtra && columns[j].role == ColumnRole::kExtra &&
          columns[i].name == columns[j].name) {
        return MakeError(ErrorCode::kInvalidArgument,
                         std::string(what) + " names column \"" + columns[i].name + "\" twice");
      }
    }
  }
  return Status::Ok();
}

std::vector<Column> ParseColumnList(std::string_view list) {
  std::vector<Column> out;
  size_t start = 0;
  const bool has_comma = list.find_first_of(",;") != std::string_view::npos;
  auto separator = [has_comma](char c) {
    return has_comma ? (c == ',' || c == ';') : std::isspace(static_cast<unsigned char>(c)) != 0;
  };
  for (size_t i = 0; i <= list.size(); ++i) {
    if (i == list.size() || separator(list[i])) {
      const std::string_view token = list.substr(start, i - start);
      if (has_comma || !token.empty()) out.push_back(ResolveColumnName(token));
      start = i + 1;
    }
  }
  return out;
}

std::optional<std::vector<Column>> DefaultColumns(size_t count) {
  const char* list = nullptr;
  switch (count) {
    case 3: list = "x,y,z"; break;
    case 4: list = "x,y,z,intensity"; break;
    case 6: list = "x,y,z,r,g,b"; break;
    case 7: list = "x,y,z,intensity,r,g,b"; break;
    case 9: list = "x,y,z,r,g,b,nx,ny,nz"; break;
    default: return std::nullopt;
  }
  return ParseColumnList(list);
}

}  // namespace asbuilt::io::text
