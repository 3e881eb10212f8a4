#include "clients/cli/seeds_shorthand.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace asbuilt::cli {
namespace {

using nlohmann::json;

grpc::Status Invalid(std::string_view source, const std::string& where, const std::string& what) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("{}: {}: {}", source, where, what));
}

// [x, y, z] of three finite numbers; doubles, so x = 500000.0012 survives.
grpc::Status ParsePoint(const json& value, std::string_view source, const std::string& where, v1::Vec3d* point) {
  bool ok = value.is_array() && value.size() == 3;
  for (size_t i = 0; ok && i < 3; ++i) ok = value[i].is_number() && std::isfinite(value[i].get<double>());
  if (!ok) return Invalid(source, where, fmt::format("expected [x, y, z] of 3 finite numbers, got {}", value.dump()));
  point->set_x(value[0].get<double>());
  point->set_y(value[1].get<double>());
  point->set_z(value[2].get<double>());
  return grpc::Status::OK;
}

grpc::Status ParseObjects(const json& objects, std::string_view source, std::vector<v1::SeedGroup>* seeds) {
  if (!objects.is_array()) return Invalid(source, "objects", "expected an array of {\"id\": ..., \"picks\": [...]}");
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string where = fmt::format("objects[{}]", i);
    const json& object = objects[i];
    if (!object.is_object()) return Invalid(source, where, "expected {\"id\": ..., \"picks\": [[x, y, z], ...]}");
    for (const auto& [key, unused] : object.items()) {
      if (key != "id" && key != "picks") return Invalid(source, where, fmt::format("unknown key '{}' (id, picks)", key));
    }
    if (!object.contains("id") || !object["id"].is_string()) return Invalid(source, where + ".id", "expected a string");
    if (!object.contains("picks") || !object["picks"].is_array() || object["picks"].empty()) {
      return Invalid(source, where + ".picks", "expected a non-empty array of [x, y, z]");
    }
    v1::SeedGroup group;
    group.set_object_id(object["id"].get<std::string>());
    group.set_role(v1::SEED_ROLE_OBJECT);
    for (size_t p = 0; p < object["picks"].size(); ++p) {
      const std::string point_where = fmt::format("{}.picks[{}]", where, p);
      if (auto st = ParsePoint(object["picks"][p], source, point_where, group.add_points()); !st.ok()) return st;
    }
    seeds->push_back(std::move(group));
  }
  return grpc::Status::OK;
}

grpc::Status ParseRole(const json& document, const char* key, v1::SeedRole role, std::string_view source,
                       std::vector<v1::SeedGroup>* seeds) {
  if (!document.contains(key)) return grpc::Status::OK;
  v1::SeedGroup group;
  group.set_object_id(key);
  group.set_role(role);
  if (auto st = ParsePoint(document[key], source, key, group.add_points()); !st.ok()) return st;
  seeds->push_back(std::move(group));
  return grpc::Status::OK;
}

}  // namespace

grpc::Status ParseSeedShorthand(const json& document, std::string_view source, std::vector<v1::SeedGroup>* seeds) {
  seeds->clear();
  for (const auto& [key, unused] : document.items()) {
    if (key != "objects" && key != "ground" && key != "component") {
      return Invalid(source, key,
                     "unknown key; a seed file is {\"objects\": [...]} (fit_pipes), {\"ground\": [x, y, z], "
                     "\"component\": [x, y, z]} (measure, segment) or a JSON array of SeedGroup");
    }
  }
  if (document.contains("objects") && (document.contains("ground") || document.contains("component"))) {
    return Invalid(source, "objects", "give either objects (fit_pipes) or ground/component (measure), not both");
  }
  if (document.contains("objects")) return ParseObjects(document["objects"], source, seeds);
  if (auto st = ParseRole(document, "ground", v1::SEED_ROLE_GROUND, source, seeds); !st.ok()) return st;
  return ParseRole(document, "component", v1::SEED_ROLE_COMPONENT, source, seeds);
}

}  // namespace asbuilt::cli
