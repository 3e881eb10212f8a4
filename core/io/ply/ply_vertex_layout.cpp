#include "core/io/ply/ply_vertex_layout.h"
#include "core/common/ascii_text.h"

#include <array>
#include <cctype>
#include <optional>

namespace asbuilt::io {
namespace {

// Names other programs use for the channels we know (CloudCompare writes
// scalar_*, MeshLab diffuse_*, Open3D/PCL the short ones).
std::optional<PointTarget> TargetOf(std::string_view lower) {
  struct Entry { std::string_view name; PointTarget target; };
  static constexpr Entry kNames[] = {
      {"x", PointTarget::kX},
      {"y", PointTarget::kY},
      {"z", PointTarget::kZ},
      {"nx", PointTarget::kNormalX},
      {"ny", PointTarget::kNormalY},
      {"nz", PointTarget::kNormalZ},
      {"normal_x", PointTarget::kNormalX},
      {"normal_y", PointTarget::kNormalY},
      {"normal_z", PointTarget::kNormalZ},
      {"red", PointTarget::kRed},
      {"green", PointTarget::kGreen},
      {"blue", PointTarget::kBlue},
      {"diffuse_red", PointTarget::kRed},
      {"diffuse_green", PointTarget::kGreen},
      {"diffuse_blue", PointTarget::kBlue},
      {"intensity", PointTarget::kIntensity},
      {"scalar_intensity", PointTarget::kIntensity},
      {"reflectance", PointTarget::kIntensity},
      {"curvature", PointTarget::kCurvature},
      {"label", PointTarget::kLabel},
      {"class", PointTarget::kLabel},
      {"classification", PointTarget::kLabel},
      {"scalar_label", PointTarget::kLabel},
      {"object_id", PointTarget::kObjectId},
      {"instance", PointTarget::kObjectId},
  };
  for (const auto& e : kNames) {
    if (e.name == lower) return e.target;
  }
  return std::nullopt;
}

constexpr size_t kTargetCount = static_cast<size_t>(PointTarget::kExtra) + 1;

bool IsNormal(PointTarget t) {
  return t == PointTarget::kNormalX || t == PointTarget::kNormalY || t == PointTarget::kNormalZ;
}
bool IsColor(PointTarget t) {
  return t == PointTarget::kRed || t == PointTarget::kGreen || t == PointTarget::kBlue;
}

}  // namespace

Result<PlyVertexLayout> MakePlyVertexLayout(const PlyElement& vertex, const FileReader& reader) {
  PlyVertexLayout layout;
  std::array<bool, kTargetCount> used{};
  for (const auto& p : vertex.properties) {
    if (p.is_list) {
      layout.skipped_lists.push_back(p.name);
      continue;
    }
    DecodedField f;
    f.type = p.type;
    const auto target = TargetOf(AsciiLower(p.name));
    if (target && !used[static_cast<size_t>(*target)]) {
      f.target = *target;
      used[static_cast<size_t>(*target)] = true;
    } else {
      f.target = PointTarget::kExtra;  // a second "intensity" is kept as itself
    }
    f.extra_name = p.name;
    layout.packed_offsets.push_back(layout.packed_size);
    layout.packed_size += ScalarTypeSize(p.type);
    layout.fields.push_back(std::move(f));
  }
  for (const char* axis : {"x", "y", "z"}) {
    const auto t = static_cast<size_t>(*TargetOf(axis));
    if (!used[t]) {
      return reader.ErrorAt(vertex.header_offset,
                            std::string("element 'vertex' has no '") + axis + "' property");
    }
  }
  // A normal or colour needs all three components; a lone "red" stays an extra field.
  const bool normals = used[static_cast<size_t>(PointTarget::kNormalX)] &&
                       used[static_cast<size_t>(PointTarget::kNormalY)] &&
                       used[static_cast<size_t>(PointTarget::kNormalZ)];
  const bool colors = used[static_cast<size_t>(PointTarget::kRed)] &&
                      used[static_cast<size_t>(PointTarget::kGreen)] &&
                      used[static_cast<size_t>(PointTarget::kBlue)];
  for (auto& f : layout.fields) {
    if ((IsNormal(f.target) && !normals) || (IsColor(f.target) && !colors)) {
      f.target = PointTarget::kExtra;
    }
  }
  for (auto& f : layout.fields) {
    if (f.target != PointTarget::kExtra) f.extra_name.clear();
  }
  return layout;
}

}  // namespace asbuilt::io
