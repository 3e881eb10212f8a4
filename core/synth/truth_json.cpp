#include "core/synth/truth_json.h"

#include "core/io/base/file_writer.h"
#include "core/synth/json_node.h"

namespace asbuilt::synth {

namespace {

using json::Json;
using json::Node;
using Eigen::Vector3d;

// ---- writing -------------------------------------------------------------

Json V3(const Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json Points(const std::vector<Vector3d>& points) {
  Json a = Json::array();
  for (const auto& p : points) a.push_back(V3(p));
  return a;
}

Json CylinderJson(const CylinderTruth& c) {
  return {{"axis_point", V3(c.axis_point)}, {"direction", V3(c.direction)}, {"radius", c.radius},
          {"length", c.length},            {"standard", c.standard},       {"nominal", c.nominal}};
}

Json ObjectJson(const ObjectTruth& o) {
  Json j = {{"id", o.id},
            {"type", ObjectTypeName(o.type)},
            {"class", Label(o.label())},
            {"name", o.name},
            {"line", o.line},
            {"material", o.material},
            {"points", o.point_count},
            {"connected_to", o.connected_to}};
  if (!o.bounds.empty()) j["bounds"] = {{"min", V3(o.bounds.min)}, {"max", V3(o.bounds.max)}};
  if (o.cylinder) j["cylinder"] = CylinderJson(*o.cylinder);
  if (o.elbow) {
    const ElbowTruth& e = *o.elbow;
    j["elbow"] = {{"centre", V3(e.centre)},          {"start_direction", V3(e.start_direction)},
                  {"plane_normal", V3(e.plane_normal)}, {"bend_radius", e.bend_radius},
                  {"tube_radius", e.tube_radius},     {"angle_rad", e.angle_rad},
                  {"start_point", V3(e.start_point)}, {"end_point", V3(e.end_point)},
                  {"standard", e.standard},           {"nominal", e.nominal}};
  }
  if (o.tee) j["tee"] = {{"run", CylinderJson(o.tee->run)}, {"branch", CylinderJson(o.tee->branch)}};
  if (o.reducer) {
    const ReducerTruth& r = *o.reducer;
    j["reducer"] = {{"axis_point", V3(r.axis_point)}, {"direction", V3(r.direction)},
                    {"length", r.length},            {"radius_start", r.radius_start},
                    {"radius_end", r.radius_end},    {"standard", r.standard},
                    {"nominal_start", r.nominal_start}, {"nominal_end", r.nominal_end}};
  }
  if (o.flange) {
    const FlangeTruth& f = *o.flange;
    j["flange"] = {{"axis_point", V3(f.axis_point)}, {"direction", V3(f.direction)},
                   {"outer_radius", f.outer_radius}, {"thickness", f.thickness},
                   {"pipe_radius", f.pipe_radius},   {"hub_radius", f.hub_radius},
                   {"hub_length", f.hub_length},     {"standard", f.standard},
                   {"nominal", f.nominal}};
  }
  if (o.prism) {
    Json section = Json::array();
    for (const auto& p : o.prism->section) section.push_back(Json::array({p.x(), p.y()}));
    j["prism"] = {{"base", V3(o.prism->base)},     {"axis", V3(o.prism->axis)},
                  {"u_axis", V3(o.prism->u_axis)}, {"length", o.prism->length},
                  {"section", section}};
  }
  Json faces = Json::array(), edges = Json::array(), corners = Json::array();
  for (const auto& f : o.faces) {
    faces.push_back({{"id", f.id}, {"name", f.name}, {"normal", V3(f.normal)}, {"d", f.d},
                     {"on_ground", f.on_ground}, {"vertices", Points(f.vertices)}});
  }
  for (const auto& e : o.edges) {
    edges.push_back({{"faces", e.faces}, {"start", V3(e.start)}, {"end", V3(e.end)}, {"reentrant", e.reentrant}});
  }
  for (const auto& c : o.corners) {
    corners.push_back({{"faces", c.faces}, {"position", V3(c.position)}, {"reentrant", c.reentrant}});
  }
  j["faces"] = std::move(faces);
  j["edges"] = std::move(edges);
  j["corners"] = std::move(corners);
  return j;
}

// ---- reading -------------------------------------------------------------

CylinderTruth ReadCylinder(const Node& n) {
  return {n["axis_point"].Vec3(), n["direction"].Vec3(), n["radius"].Number(), n["length"].Number(),
          n["standard"].String(), n["nominal"].String()};
}

ObjectTruth ReadObject(const Node& n) {
  ObjectTruth o;
  o.id = static_cast<int32_t>(n["id"].Integer());
  const std::string type = n["type"].String();
  const auto parsed = ParseObjectType(type);
  if (!parsed) n["type"].Fail("unknown object type '" + type + "'");
  o.type = *parsed;
  o.name = n["name"].String();
  o.line = n["line"].String();
  o.material = n["material"].String();
  const int64_t points = n["points"].Integer();
  if (points < 0) n["points"].Fail("must be >= 0");
  o.point_count = static_cast<uint64_t>(points);
  const Node links = n["connected_to"];
  for (size_t i = 0; i < links.Size(); ++i) o.connected_to.push_back(static_cast<int32_t>(links.At(i).Integer()));
  if (n.Has("bounds")) {
    o.bounds.min = n["bounds"]["min"].Vec3();
    o.bounds.max = n["bounds"]["max"].Vec3();
  }
  if (n.Has("cylinder")) o.cylinder = ReadCylinder(n["cylinder"]);
  if (n.Has("elbow")) {
    const Node e = n["elbow"];
    o.elbow = ElbowTruth{e["centre"].Vec3(),      e["start_direction"].Vec3(), e["plane_normal"].Vec3(),
                         e["bend_radius"].Number(), e["tube_radius"].Number(), e["angle_rad"].Number(),
                         e["start_point"].Vec3(), e["end_point"].Vec3(),     e["standard"].String(),
                         e["nominal"].String()};
  }
  if (n.Has("tee")) o.tee = TeeTruth{ReadCylinder(n["tee"]["run"]), ReadCylinder(n["tee"]["branch"])};
  if (n.Has("reducer")) {
    const Node r = n["reducer"];
    o.reducer = ReducerTruth{r["axis_point"].Vec3(),   r["direction"].Vec3(),        r["length"].Number(),
                             r["radius_start"].Number(), r["radius_end"].Number(),   r["standard"].String(),
                             r["nominal_start"].String(), r["nominal_end"].String()};
  }
  if (n.Has("flange")) {
    const Node f = n["flange"];
    o.flange = FlangeTruth{f["axis_point"].Vec3(),   f["direction"].Vec3(),   f["outer_radius"].Number(),
                           f["thickness"].Number(),  f["pipe_radius"].Number(), f["hub_radius"].Number(),
                           f["hub_length"].Number(), f["standard"].String(),   f["nominal"].String()};
  }
  if (n.Has("prism")) {
    const Node p = n["prism"];
    PrismTruth prism{p["base"].Vec3(), p["axis"].Vec3(), p["u_axis"].Vec3(), p["length"].Number(), {}};
    const Node section = p["section"];
    for (size_t i = 0; i < section.Size(); ++i) {
      const Node uv = section.At(i);
      if (uv.Size() != 2) uv.Fail("expected 2 numbers");
      prism.section.emplace_back(uv.At(0).Number(), uv.At(1).Number());
    }
    o.prism = std::move(prism);
  }
  const Node faces = n["faces"], edges = n["edges"], corners = n["corners"];
  for (size_t i = 0; i < faces.Size(); ++i) {
    const Node f = faces.At(i);
    o.faces.push_back({static_cast<int>(f["id"].Integer()), f["name"].String(), f["normal"].Vec3(), f["d"].Number(),
                       f["on_ground"].Bool(), f["vertices"].Vec3s()});
  }
  for (size_t i = 0; i < edges.Size(); ++i) {
    const Node e = edges.At(i);
    o.edges.push_back({e["faces"].Ints<2>(), e["start"].Vec3(), e["end"].Vec3(), e["reentrant"].Bool()});
  }
  for (size_t i = 0; i < corners.Size(); ++i) {
    const Node c = corners.At(i);
    o.corners.push_back({c["faces"].Ints<3>(), c["position"].Vec3(), c["reentrant"].Bool()});
  }
  return o;
}

SceneTruth ReadScene(const Node& root) {
  if (root["schema"].String() != kTruthSchema) root["schema"].Fail("not an " + std::string(kTruthSchema) + " file");
  const int64_t version = root["version"].Integer();
  if (version < 1 || version > kTruthVersion) {
    root["version"].Fail("version " + std::to_string(version) + " is not supported (this reader knows 1.." +
                         std::to_string(kTruthVersion) + ")");
  }
  SceneTruth t;
  t.scene = root["scene"].String();
  const int64_t seed = root["seed"].Integer();
  t.seed = static_cast<uint64_t>(seed);
  t.origin = root["origin"].Vec3();
  t.ground_z = root["ground_z"].Number();
  if (root.Has("acquisition")) {
    const Node a = root["acquisition"];
    AcquisitionTruth acq;
    acq.kind = a["kind"].String();
    acq.positions = a["positions"].Vec3s();
    acq.noise_sigma_m = a["noise_sigma_m"].Number();
    acq.points = static_cast<uint64_t>(a["points"].Integer());
    acq.outlier_points = static_cast<uint64_t>(a["outlier_points"].Integer());
    acq.mixed_pixel_points = static_cast<uint64_t>(a["mixed_pixel_points"].Integer());
    t.acquisition = std::move(acq);
  }
  const Node objects = root["objects"];
  for (size_t i = 0; i < objects.Size(); ++i) t.objects.push_back(ReadObject(objects.At(i)));
  return t;
}

}  // namespace

std::string TruthToJson(const SceneTruth& truth) {
  Json classes = Json::array();
  for (SynthClass c : kAllClasses) classes.push_back({{"label", Label(c)}, {"name", ClassName(c)}});
  Json j = {{"schema", kTruthSchema}, {"version", kTruthVersion}, {"scene", truth.scene},
            {"seed", truth.seed},     {"origin", V3(truth.origin)}, {"ground_z", truth.ground_z},
            {"classes", classes}};
  if (truth.acquisition) {
    const AcquisitionTruth& a = *truth.acquisition;
    j["acquisition"] = {{"kind", a.kind},
                        {"positions", Points(a.positions)},
                        {"noise_sigma_m", a.noise_sigma_m},
                        {"points", a.points},
                        {"outlier_points", a.outlier_points},
                        {"mixed_pixel_points", a.mixed_pixel_points}};
  }
  Json objects = Json::array();
  for (const auto& o : truth.objects) objects.push_back(ObjectJson(o));
  j["objects"] = std::move(objects);
  return j.dump(1) + "\n";
}

Status WriteTruthJson(const SceneTruth& truth, const std::string& path) {
  auto writer = io::FileWriter::Create(path);
  if (!writer.ok()) return writer.error();
  (*writer)->Write(TruthToJson(truth));
  return (*writer)->Commit();
}

Result<SceneTruth> ParseTruthJson(std::string_view text, std::string_view source_name) {
  return json::ParseJsonDocument<SceneTruth>(text, source_name, [](const json::Node& root) { return ReadScene(root); });
}

Result<SceneTruth> ReadTruthJson(const std::string& path) {
  auto text = json::ReadTextFile(path);
  if (!text.ok()) return text.error();
  return ParseTruthJson(*text, path);
}

}  // namespace asbuilt::synth
