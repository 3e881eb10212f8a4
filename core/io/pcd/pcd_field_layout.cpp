#include "core/io/pcd/pcd_field_layout.h"
#include "core/common/ascii_text.h"

#include <array>
#include <cctype>
#include <optional>

namespace asbuilt::io {
namespace {

std::optional<PointTarget> TargetOf(std::string_view lower) {
  struct Entry { std::string_view name; PointTarget target; };
  static constexpr Entry kNames[] = {
      {"x", PointTarget::kX},
      {"y", PointTarget::kY},
      {"z", PointTarget::kZ},
      {"normal_x", PointTarget::kNormalX},
      {"normal_y", PointTarget::kNormalY},
      {"normal_z", PointTarget::kNormalZ},
      {"nx", PointTarget::kNormalX},
      {"ny", PointTarget::kNormalY},
      {"nz", PointTarget::kNormalZ},
      {"rgb", PointTarget::kPackedRgb},
      {"rgba", PointTarget::kPackedRgb},
      {"intensity", PointTarget::kIntensity},
      {"curvature", PointTarget::kCurvature},
      {"label", PointTarget::kLabel},
      {"object_id", PointTarget::kObjectId},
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

}  // namespace

Result<PcdLayout> MakePcdLayout(const PcdHeader& header, const FileReader& reader) {
  PcdLayout layout;
  std::array<bool, kTargetCount> used{};
  size_t value_index = 0;
  for (size_t fi = 0; fi < header.fields.size(); ++fi) {
    const PcdField& f = header.fields[fi];
    const size_t first_value = value_index;
    value_index += f.count;
    if (f.name == "_") continue;  // padding
    const auto target = TargetOf(AsciiLower(f.name));
    const bool is_position =
        target && (*target == PointTarget::kX || *target == PointTarget::kY || *target == PointTarget::kZ);
    if (is_position && f.count != 1) {
      return reader.ErrorAt(header.data_line_offset,
                            "field '" + f.name + "' has COUNT " + std::to_string(f.count) + ", expected 1");
    }
    if (f.count > kMaxPcdCountAsExtras) {
      layout.warnings.push_back("field '" + f.name + "' with COUNT " + std::to_string(f.count) +
                                " skipped (a descriptor, not a point attribute)");
      continue;
    }
    for (size_t k = 0; k < f.count; ++k) {
      PcdSlot slot;
      slot.field_index = fi;
      slot.element = k;
      slot.record_offset = f.offset + k * f.size;
      slot.value_index = first_value + k;
      slot.field.type = f.scalar_type;
      // rgb/rgba only as PCL packs it: one 4-byte value.
      const bool packable = !(target == PointTarget::kPackedRgb) || f.size == 4;
      if (f.count == 1 && target && packable && !used[static_cast<size_t>(*target)]) {
        slot.field.target = *target;
        used[static_cast<size_t>(*target)] = true;
      } else {
        slot.field.target = PointTarget::kExtra;
        slot.field.extra_name = f.count == 1 ? f.name : f.name + "_" + std::to_string(k);
      }
      layout.slots.push_back(std::move(slot));
    }
  }
  for (const char* axis : {"x", "y", "z"}) {
    if (!used[static_cast<size_t>(*TargetOf(axis))]) {
      return reader.ErrorAt(header.data_line_offset,
                            std::string("the header has no '") + axis + "' field");
    }
  }
  const bool normals = used[static_cast<size_t>(PointTarget::kNormalX)] &&
                       used[static_cast<size_t>(PointTarget::kNormalY)] &&
                       used[static_cast<size_t>(PointTarget::kNormalZ)];
  for (auto& s : layout.slots) {
    if (IsNormal(s.field.target) && !normals) {
      s.field.target = PointTarget::kExtra;
      s.field.extra_name = header.fields[s.field_index].name;
    }
  }
  return layout;
}

}  // namespace asbuilt::io
