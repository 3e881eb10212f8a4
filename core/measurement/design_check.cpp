#include "core/measurement/design_check.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace asbuilt {

namespace {

using nlohmann::json;

constexpr double kMatchFraction = 0.05;
constexpr double kMatchTolerances = 10.0;

Error Bad(std::string_view source, const std::string& what) {
  return MakeError(ErrorCode::kInvalidData, std::string(source) + ": " + what);
}

std::optional<DimensionKind> ParseKind(const std::string& name) {
  for (DimensionKind k : {DimensionKind::kEdgeLength, DimensionKind::kFaceDistance, DimensionKind::kAngle}) {
    if (name == DimensionKindName(k)) return k;
  }
  return std::nullopt;
}

Result<double> Number(const json& entry, const char* field, std::string_view source, const std::string& where,
                      bool positive) {
  const auto it = entry.find(field);
  if (it == entry.end() || !it->is_number() || !std::isfinite(it->get<double>()) ||
      (positive ? !(it->get<double>() > 0.0) : !(it->get<double>() >= 0.0))) {
    return Bad(source, where + ": " + field + " must be a " + (positive ? "positive" : "non-negative") + " number");
  }
  return it->get<double>();
}

Result<DesignDimension> ParseEntry(const json& entry, std::string_view source, const std::string& where) {
  if (!entry.is_object()) return Bad(source, where + " must be an object");
  DesignDimension d;
  d.name = entry.value("name", "");
  if (d.name.empty()) return Bad(source, where + ": name must be a non-empty string");
  const std::string kind = entry.value("kind", std::string(DimensionKindName(DimensionKind::kEdgeLength)));
  const auto parsed = ParseKind(kind);
  if (!parsed) return Bad(source, where + ": kind \"" + kind + "\" is not edge_length, face_distance or angle");
  d.kind = *parsed;
  auto nominal = Number(entry, "nominal", source, where, true);
  if (!nominal.ok()) return nominal.error();
  d.nominal = *nominal;
  for (const char* field : {"plus", "minus"}) {
    if (!entry.contains(field)) continue;
    auto v = Number(entry, field, source, where, false);
    if (!v.ok()) return v.error();
    (std::string(field) == "plus" ? d.plus : d.minus) = *v;
  }
  if (entry.contains("measured")) {
    if (!entry["measured"].is_string()) return Bad(source, where + ": measured must be a string");
    d.measured = entry["measured"].get<std::string>();
  }
  return d;
}

bool Matchable(const Dimension& m, DimensionKind kind) {
  if (m.kind != kind) return false;
  if (kind == DimensionKind::kEdgeLength) return !m.open;
  if (kind == DimensionKind::kFaceDistance) return m.opposite;
  return true;
}

}  // namespace

Result<DesignDimensions> ParseDesignDimensions(std::string_view text, std::string_view source) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    return Bad(source, "byte " + std::to_string(e.byte) + ": not valid JSON");
  }
  if (!doc.is_object()) return Bad(source, "the design must be a JSON object");
  DesignDimensions design;
  if (doc.contains("component")) {
    if (!doc["component"].is_string()) return Bad(source, "component must be a string");
    design.component = doc["component"].get<std::string>();
  }
  if (!doc.contains("dimensions") || !doc["dimensions"].is_array() || doc["dimensions"].empty()) {
    return Bad(source, "dimensions must be a non-empty array");
  }
  for (size_t i = 0; i < doc["dimensions"].size(); ++i) {
    auto d = ParseEntry(doc["dimensions"][i], source, "dimensions[" + std::to_string(i) + "]");
    if (!d.ok()) return d.error();
    design.dimensions.push_back(std::move(*d));
  }
  return design;
}

std::vector<DesignCheck> CheckAgainstDesign(const std::vector<Dimension>& measured, const DesignDimensions& design,
                                            const ToleranceTable& table) {
  std::vector<bool> used(measured.size(), false);
  std::vector<DesignCheck> checks;
  for (const DesignDimension& d : design.dimensions) {
    DesignCheck c;
    c.name = d.name;
    c.kind = d.kind;
    c.nominal = d.nominal;
    const auto rule = ToleranceFor(table, d.kind, d.nominal);
    c.plus = d.plus.value_or(rule ? rule->plus : 0.0);
    c.minus = d.minus.value_or(rule ? rule->minus : 0.0);
    const double reach = std::max(kMatchFraction * d.nominal, kMatchTolerances * std::max(c.plus, c.minus));
    std::optional<size_t> pick;
    for (size_t i = 0; i < measured.size(); ++i) {
      if (used[i]) continue;
      if (!d.measured.empty()) {
        if (measured[i].name == d.measured) pick = i;
        continue;
      }
      if (!Matchable(measured[i], d.kind)) continue;
      const double off = std::abs(measured[i].value - d.nominal);
      if (off <= reach && (!pick || off < std::abs(measured[*pick].value - d.nominal))) pick = i;
    }
    if (pick) {
      used[*pick] = true;
      c.found = true;
      c.measured_name = measured[*pick].name;
      c.measured = measured[*pick].value;
      c.uncertainty = measured[*pick].uncertainty;
      c.deviation = c.measured - c.nominal;
      c.pass = c.deviation <= c.plus + 1e-12 && -c.deviation <= c.minus + 1e-12;
    }
    checks.push_back(std::move(c));
  }
  return checks;
}

}  // namespace asbuilt
