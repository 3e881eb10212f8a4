#include "core/bim/ifc4_mep_design_writer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/bim/ifc_guid.h"
#include "core/bim/mep_component_geometry.h"
#include "core/bim/web_ifc_test_util.h"
#include "tests/support/test_support.h"

namespace asbuilt::bim {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;
using Eigen::Vector3d;

const Vector3d kOrigin(500000.0, 4000000.0, 100.0);

DesignSection Round(double r) {
  DesignSection s;
  s.shape = SectionShape::kRound;
  s.radius = r;
  return s;
}
DesignSection Rect(double w, double h) {
  DesignSection s;
  s.shape = SectionShape::kRectangular;
  s.width = w;
  s.height = h;
  return s;
}
DesignPort Port(const Vector3d& at, const Vector3d& outward) {
  DesignPort p;
  p.position = at;
  p.direction = outward.normalized();
  return p;
}

// A small design with every component kind: a round run (segment, 90 deg
// horizontal elbow, segment, reducing tee with a branch, reducer, segment,
// vertical elbow, riser) and a duct run (segment, mitred elbow, segment, tee
// with a smaller branch), plus one structural element of each kind.
class SmallDesign {
 public:
  SmallDesign() {
    const double r = 0.05715, r3 = 0.04445, bend = 0.1524, c = 0.1023;
    const Vector3d a = kOrigin + Vector3d(2.123456, 3.654321, 3.1);
    const Vector3d b = a + Vector3d(2, 0, 0);
    const int s1 = Segment(DesignKind::kPipeSegment, a, b, Round(r), "S1");
    const Vector3d corner = b + bend * Vector3d::UnitX();
    const int e1 = Elbow(DesignKind::kPipeFitting, corner, b, Vector3d::UnitX(), corner + bend * Vector3d::UnitY(),
                         Vector3d::UnitY(), Round(r), bend, "E1");
    const Vector3d s2_end = corner + Vector3d(0, bend + 1.5, 0);
    const int s2 = Segment(DesignKind::kPipeSegment, corner + bend * Vector3d::UnitY(), s2_end, Round(r), "S2");
    const Vector3d mid = s2_end + c * Vector3d::UnitY();
    const int t1 = Tee(DesignKind::kPipeFitting, mid, Vector3d::UnitY(), c, Vector3d::UnitX(), c, Round(r), Round(r3), "T1");
    const int s3 = Segment(DesignKind::kPipeSegment, mid + c * Vector3d::UnitX(), mid + Vector3d(c + 1.0, 0, 0),
                           Round(r3), "S3");
    const Vector3d r_start = mid + c * Vector3d::UnitY(), r_end = r_start + 0.10715 * Vector3d::UnitY();
    DesignComponent reducer = Base(DesignKind::kPipeFitting, FittingKind::kReducer, Round(r), "R1");
    reducer.section2 = Round(r3);
    reducer.start = reducer.end = 0.5 * (r_start + r_end);
    reducer.ports = {Port(r_start, -Vector3d::UnitY()), Port(r_end, Vector3d::UnitY())};
    const int r1 = Add(reducer);
    const Vector3d s4_end = r_end + Vector3d(0, 1.0, 0);
    const int s4 = Segment(DesignKind::kPipeSegment, r_end, s4_end, Round(r3), "S4");
    const double bend3 = 0.1143;
    const Vector3d corner2 = s4_end + bend3 * Vector3d::UnitY();
    const int e2 = Elbow(DesignKind::kPipeFitting, corner2, s4_end, Vector3d::UnitY(), corner2 - bend3 * Vector3d::UnitZ(),
                         -Vector3d::UnitZ(), Round(r3), bend3, "E2");
    const int s5 = Segment(DesignKind::kPipeSegment, corner2 - bend3 * Vector3d::UnitZ(),
                           corner2 - Vector3d(0, 0, bend3 + 0.5), Round(r3), "S5");
    for (auto [x, y] : {std::pair{s1, e1}, {e1, s2}, {s2, t1}, {t1, s3}, {t1, r1}, {r1, s4}, {s4, e2}, {e2, s5}}) {
      Connect(x, y);
    }

    const Vector3d d = kOrigin + Vector3d(2.5, 9.25, 3.0);
    const Vector3d d_end = d + Vector3d(3, 0, 0);
    const int d1 = Segment(DesignKind::kDuctSegment, d, d_end, Rect(0.6, 0.3), "D1");
    const Vector3d k = d_end + 0.4 * Vector3d::UnitX();
    const int de1 = Elbow(DesignKind::kDuctFitting, k, d_end, Vector3d::UnitX(), k - 0.4 * Vector3d::UnitY(),
                          -Vector3d::UnitY(), Rect(0.6, 0.3), 0.0, "DE1");
    const Vector3d d2_end = k - Vector3d(0, 2.4, 0);
    const int d2 = Segment(DesignKind::kDuctSegment, k - 0.4 * Vector3d::UnitY(), d2_end, Rect(0.6, 0.3), "D2");
    const Vector3d mid2 = d2_end - 0.35 * Vector3d::UnitY();
    const int dt1 = Tee(DesignKind::kDuctFitting, mid2, -Vector3d::UnitY(), 0.35, Vector3d::UnitX(), 0.45,
                        Rect(0.6, 0.3), Rect(0.4, 0.2), "DT1");
    const int d3 = Segment(DesignKind::kDuctSegment, mid2 + 0.45 * Vector3d::UnitX(), mid2 + Vector3d(1.95, 0, 0),
                           Rect(0.4, 0.2), "D3");
    for (auto [x, y] : {std::pair{d1, de1}, {de1, d2}, {d2, dt1}, {dt1, d3}}) Connect(x, y);

    Box(StructureKind::kWall, kOrigin + Vector3d(5, -0.1, 2), Vector3d(5, 0.1, 2), 0.0);
    Box(StructureKind::kColumn, kOrigin + Vector3d(7.3, 6.1, 2), Vector3d(0.2, 0.2, 2), 0.3);
    Box(StructureKind::kBeam, kOrigin + Vector3d(5, 6.1, 3.8), Vector3d(5, 0.15, 0.2), 0.0);
    Box(StructureKind::kSlab, kOrigin + Vector3d(5, 6, 4.1), Vector3d(5, 6, 0.1), 0.0);
    Box(StructureKind::kOther, kOrigin + Vector3d(3, 3.654321, 3.5), Vector3d(0.006, 0.006, 0.34), 0.0);
    // Two components and one structural element carry GlobalIds of their own.
    model.components[0].guid = "0a1B2c3D4e5F6g7H8i9J0k";
    model.components[9].guid = DeterministicIfcGuid("external/D1");
    model.structure[1].guid = DeterministicIfcGuid("external/column");
  }

  DesignModel model;

 private:
  DesignComponent Base(DesignKind kind, FittingKind fitting, const DesignSection& s, const std::string& name) {
    DesignComponent c;
    c.kind = kind;
    c.fitting = fitting;
    c.section = s;
    c.name = name;
    return c;
  }
  int Add(DesignComponent c) {
    model.components.push_back(std::move(c));
    return static_cast<int>(model.components.size()) - 1;
  }
  int Segment(DesignKind kind, const Vector3d& a, const Vector3d& b, const DesignSection& s, const std::string& name) {
    DesignComponent c = Base(kind, FittingKind::kNone, s, name);
    c.start = a;
    c.end = b;
    const Vector3d d = (b - a).normalized();
    c.ports = {Port(a, -d), Port(b, d)};
    return Add(std::move(c));
  }
  int Elbow(DesignKind kind, const Vector3d& corner, const Vector3d& p1, const Vector3d& flow_in, const Vector3d& p2,
            const Vector3d& flow_out, const DesignSection& s, double bend, const std::string& name) {
    DesignComponent c = Base(kind, FittingKind::kElbow, s, name);
    c.start = c.end = corner;
    c.bend_radius = bend;
    c.bend_angle = std::acos(flow_in.dot(flow_out));
    c.ports = {Port(p1, -flow_in), Port(p2, flow_out)};
    return Add(std::move(c));
  }
  int Tee(DesignKind kind, const Vector3d& mid, const Vector3d& run, double half_run, const Vector3d& branch,
          double branch_length, const DesignSection& s, const DesignSection& s2, const std::string& name) {
    DesignComponent c = Base(kind, FittingKind::kTee, s, name);
    c.section2 = s2;
    c.start = c.end = mid;
    c.ports = {Port(mid - half_run * run, -run), Port(mid + half_run * run, run),
               Port(mid + branch_length * branch, branch)};
    return Add(std::move(c));
  }
  void Connect(int a, int b) {
    DesignConnection c;
    c.a = a;
    c.b = b;
    model.connections.push_back(c);
  }
  void Box(StructureKind kind, const Vector3d& centre, const Vector3d& half, double yaw) {
    StructuralElement e;
    e.kind = kind;
    e.centre = centre;
    e.axes = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
    e.half_extents = half;
    model.structure.push_back(e);
  }
};

IfcMepDesignInfo Info(const std::string& crs) {
  IfcMepDesignInfo info;
  info.project.origin = kOrigin;
  info.project.crs = crs;
  info.project.guid_key = "mep-writer-test";
  info.project.storey_name = "Level 3";
  info.nominal_size = {"NPS 4"};
  info.nominal_diameter_m = {0.1016};
  return info;
}

Vector3d Vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// Distance from p to the solids, counting the flat end faces of straight
// pieces and frustums (web-ifc closes extrusions and revolutions).
double DistanceWithEnds(const ComponentSolids& solids, const Vector3d& p) {
  double best = DistanceToSolids(solids, p);
  const auto end_face = [&](const Vector3d& a, const Vector3d& b, double reach) {
    const Vector3d d = (b - a).normalized();
    for (const Vector3d& at : {a, b}) {
      const double axial = std::abs((p - at).dot(d));
      const double radial = ((p - at) - (p - at).dot(d) * d).norm();
      if (radial <= reach + 1e-6) best = std::min(best, axial);
    }
  };
  for (const auto& s : solids.straights) {
    end_face(s.start, s.end, s.section.shape == SectionShape::kRound ? s.section.radius
                                                                     : 0.5 * std::hypot(s.section.width, s.section.height));
  }
  for (const auto& f : solids.frustums) end_face(f.start, f.end, std::max(f.radius_start, f.radius_end));
  return best;
}

const char* Entity(DesignKind k) {
  switch (k) {
    case DesignKind::kPipeSegment: return "IfcPipeSegment";
    case DesignKind::kPipeFitting: return "IfcPipeFitting";
    case DesignKind::kDuctSegment: return "IfcDuctSegment";
    case DesignKind::kDuctFitting: return "IfcDuctFitting";
  }
  return "";
}

const char* Predefined(const DesignComponent& c) {
  if (c.fitting == FittingKind::kNone) return "RIGIDSEGMENT";
  return c.fitting == FittingKind::kElbow ? "BEND" : c.fitting == FittingKind::kTee ? "JUNCTION" : "TRANSITION";
}

void ExpectWebIfcSeesTheDesign(const nlohmann::json& seen, const DesignModel& written, const Vector3d& offset) {
  EXPECT_EQ(seen["schema"], "IFC4");
  const auto& n = seen["counts"];
  EXPECT_EQ(n["IfcPipeSegment"], 5);
  EXPECT_EQ(n["IfcPipeFitting"], 4);
  EXPECT_EQ(n["IfcDuctSegment"], 3);
  EXPECT_EQ(n["IfcDuctFitting"], 2);
  EXPECT_EQ(n["IfcDistributionPort"], 2 * 12 + 3 * 2);  // 8 segments, 3 elbows, 1 reducer; 2 tees
  EXPECT_EQ(n["IfcRelNests"], 14);
  EXPECT_EQ(n["IfcRelConnectsPorts"], 12);
  EXPECT_EQ(n["IfcRevolvedAreaSolid"], 3);  // two round elbows, one reducer
  for (const char* e : {"IfcWall", "IfcColumn", "IfcBeam", "IfcSlab", "IfcBuildingElementProxy", "IfcBuildingStorey"}) {
    EXPECT_EQ(n[e], 1) << e;
  }
  EXPECT_GE(n["IfcRelDefinesByType"], 8);  // one per kind, fitting and size
  std::map<std::string, const nlohmann::json*> by_guid;
  for (const auto& e : seen["elements"]) by_guid[e["globalId"].get<std::string>()] = &e;
  ASSERT_EQ(by_guid.size(), written.components.size() + written.structure.size());

  for (const DesignComponent& c : written.components) {
    ASSERT_TRUE(by_guid.count(c.guid)) << c.name;
    const nlohmann::json& e = *by_guid[c.guid];
    EXPECT_EQ(e["entity"], Entity(c.kind)) << c.name;
    EXPECT_EQ(e["expressID"], c.step_id) << c.name;
    EXPECT_EQ(e["name"], c.name);
    EXPECT_EQ(e["predefinedType"], Predefined(c)) << c.name;
    EXPECT_EQ(e["containedIn"], "Level 3") << c.name;
    ASSERT_FALSE(e["type"].is_null()) << c.name;
    EXPECT_EQ(e["type"]["entity"], std::string(Entity(c.kind)) + "Type") << c.name;
    EXPECT_TRUE(e["psets"].contains("Pset_AsBuiltDesign")) << c.name;
    // Ports: positions and outward axes as designed, flow in at the first.
    ASSERT_EQ(e["ports"].size(), c.ports.size()) << c.name;
    for (size_t k = 0; k < c.ports.size(); ++k) {
      const auto& p = e["ports"][k];
      EXPECT_LT((Vec(p["position"]) + offset - c.ports[k].position).norm(), 1e-6) << c.name << " port " << k;
      EXPECT_LT((Vec(p["direction"]) - c.ports[k].direction).norm(), 1e-9) << c.name << " port " << k;
      EXPECT_EQ(p["flow"], k == 0 ? "SINK" : "SOURCE");
      EXPECT_EQ(p["predefinedType"], c.kind == DesignKind::kPipeSegment || c.kind == DesignKind::kPipeFitting ? "PIPE"
                                                                                                               : "DUCT");
    }
    // The mesh web-ifc builds lies on the designed solid (1 mm) and reaches
    // every port.
    const auto solids = SolidsOf(c);
    ASSERT_TRUE(solids.ok());
    const auto& vertices = e["mesh"]["vertices"];
    ASSERT_GT(vertices.size(), 8u) << c.name;
    double worst = 0.0;
    std::vector<double> nearest_port(c.ports.size(), 1e9);
    for (const auto& v : vertices) {
      const Vector3d p = Vec(v) + offset;
      worst = std::max(worst, DistanceWithEnds(*solids, p));
      for (size_t k = 0; k < c.ports.size(); ++k) {
        nearest_port[k] = std::min(nearest_port[k], (p - c.ports[k].position).norm());
      }
    }
    EXPECT_LT(worst, 1e-3) << c.name;
    const double reach = c.section.shape == SectionShape::kRound
                             ? c.section.radius
                             : 0.5 * std::hypot(c.section.width, c.section.height);
    for (size_t k = 0; k < c.ports.size(); ++k) EXPECT_LT(nearest_port[k], reach + 1e-3) << c.name << " port " << k;
  }
  for (const StructuralElement& s : written.structure) {
    ASSERT_TRUE(by_guid.count(s.guid));
    const nlohmann::json& e = *by_guid[s.guid];
    EXPECT_EQ(e["expressID"], s.step_id);
    // Every mesh vertex is a box corner, and every corner is there.
    std::vector<Vector3d> corners;
    for (int k = 0; k < 8; ++k) {
      const Vector3d sign((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
      corners.push_back(s.centre + s.axes * sign.cwiseProduct(s.half_extents));
    }
    std::vector<bool> hit(8, false);
    for (const auto& v : e["mesh"]["vertices"]) {
      const Vector3d p = Vec(v) + offset;
      double best = 1e9;
      int which = 0;
      for (int k = 0; k < 8; ++k) {
        if ((p - corners[k]).norm() < best) best = (p - corners[static_cast<size_t>(which = k)]).norm();
      }
      EXPECT_LT(best, 1e-3) << e["entity"];
      hit[static_cast<size_t>(which)] = true;
    }
    EXPECT_EQ(std::count(hit.begin(), hit.end(), true), 8) << e["entity"];
  }
  EXPECT_EQ(by_guid[written.structure[4].guid]->at("objectType"), "hanger");
  // Connections: the same element pairs as the design.
  std::set<std::pair<std::string, std::string>> seen_pairs;
  for (const auto& c : seen["connections"]) {
    seen_pairs.insert({c["relatingElement"].get<std::string>(), c["relatedElement"].get<std::string>()});
  }
  ASSERT_EQ(seen_pairs.size(), written.connections.size());
  for (const DesignConnection& c : written.connections) {
    EXPECT_TRUE(seen_pairs.count({written.components[static_cast<size_t>(c.a)].guid,
                                  written.components[static_cast<size_t>(c.b)].guid}));
  }
}

TEST(Ifc4MepDesignWriter, WebIfcSeesEveryComponentPortConnectionAndSolidGeoreferencedBySite) {
  REQUIRE_WEB_IFC();
  const SmallDesign design;
  DesignModel written;
  auto text = WriteIfc4MepDesign(design.model, Info(""), &written);
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  TempDir dir;
  WriteFile(dir.File("design.ifc"), *text);
  const nlohmann::json seen = testing::RunWebIfcScript("read_mep_ifc.js", dir.File("design.ifc"), dir);
  ASSERT_FALSE(seen.is_null());
  ExpectWebIfcSeesTheDesign(seen, written, Vector3d::Zero());  // the site placement carries the origin
}

TEST(Ifc4MepDesignWriter, WebIfcSeesTheSameDesignViaMapConversion) {
  REQUIRE_WEB_IFC();
  const SmallDesign design;
  DesignModel written;
  auto text = WriteIfc4MepDesign(design.model, Info("EPSG:32633"), &written);
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  TempDir dir;
  WriteFile(dir.File("design.ifc"), *text);
  const nlohmann::json seen = testing::RunWebIfcScript("read_mep_ifc.js", dir.File("design.ifc"), dir);
  ASSERT_FALSE(seen.is_null());
  EXPECT_EQ(seen["counts"]["IfcMapConversion"], 1);
  ExpectWebIfcSeesTheDesign(seen, written, kOrigin);  // placements are local to the map origin
}

TEST(Ifc4MepDesignWriter, GivenGuidsAreKeptOthersDerivedAndIdsPointAtTheEntities) {
  const SmallDesign design;
  DesignModel written;
  auto text = WriteIfc4MepDesign(design.model, Info(""), &written);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(written.schema, "IFC4");
  EXPECT_EQ(written.components[0].guid, "0a1B2c3D4e5F6g7H8i9J0k");
  EXPECT_EQ(written.components[9].guid, DeterministicIfcGuid("external/D1"));
  EXPECT_EQ(written.structure[1].guid, DeterministicIfcGuid("external/column"));
  std::set<std::string> guids;
  for (const auto& c : written.components) {
    EXPECT_TRUE(DecodeIfcGuid(c.guid).has_value());
    guids.insert(c.guid);
    const std::string line = "\n#" + std::to_string(c.step_id) + "=" + c.ifc_type + "('" + c.guid + "'";
    EXPECT_NE(text->find(line), std::string::npos) << line;
    for (const auto& p : c.ports) {
      EXPECT_NE(text->find("\n#" + std::to_string(p.step_id) + "=IFCDISTRIBUTIONPORT("), std::string::npos);
    }
  }
  for (const auto& s : written.structure) guids.insert(s.guid);
  EXPECT_EQ(guids.size(), written.components.size() + written.structure.size());
  for (const auto& c : written.connections) {
    EXPECT_NE(text->find("\n#" + std::to_string(c.rel_step_id) + "=IFCRELCONNECTSPORTS("), std::string::npos);
  }
  EXPECT_NE(text->find("=IFCPIPEFITTING("), std::string::npos);
  EXPECT_NE(text->find("'Pset_PipeSegmentTypeCommon'"), std::string::npos);
  EXPECT_NE(text->find("'NominalDiameter',$,IFCPOSITIVELENGTHMEASURE(0.1016)"), std::string::npos);
  EXPECT_NE(text->find("'Pset_PipeFittingTypeBend'"), std::string::npos);
  EXPECT_NE(text->find("'Pset_DuctSegmentTypeCommon'"), std::string::npos);
  // Coordinates are local to the origin: no georeferenced number in a point.
  EXPECT_EQ(text->find("IFCCARTESIANPOINT((500002."), std::string::npos);
}

TEST(Ifc4MepDesignWriter, SameInputSameBytes) {
  const SmallDesign design;
  auto a = WriteIfc4MepDesign(design.model, Info("EPSG:25832"));
  auto b = WriteIfc4MepDesign(design.model, Info("EPSG:25832"));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
  IfcMepDesignInfo other = Info("EPSG:25832");
  other.project.guid_key = "another";
  auto c = WriteIfc4MepDesign(design.model, other);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(*a, *c);  // derived GlobalIds follow the key
}

TEST(Ifc4MepDesignWriter, RefusesBadDesignsNamingTheCulprit) {
  const auto refuses = [](DesignModel m, const std::string& says) {
    auto r = WriteIfc4MepDesign(m, Info(""));
    ASSERT_FALSE(r.ok()) << says;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(says), std::string::npos) << r.error().message;
  };
  const SmallDesign design;
  refuses(DesignModel{}, "no components");
  DesignModel m = design.model;
  m.components[1].ports.pop_back();
  refuses(m, "component 1: design component 'E1': an elbow needs two ports");
  m = design.model;
  m.components[3].ports.pop_back();
  refuses(m, "component 3: design component 'T1': a tee needs three ports");
  m = design.model;
  m.components[2].end = m.components[2].start;
  refuses(m, "component 2: design component 'S2': segment has zero length");
  m = design.model;
  m.components[4].section.radius = std::nan("");
  refuses(m, "component 4");
  m = design.model;
  m.components[5].start.x() = INFINITY;
  refuses(m, "non-finite");
  m = design.model;
  m.components[2].guid = m.components[0].guid;
  refuses(m, "is used twice");
  m = design.model;
  m.components[2].guid = "not-a-guid";
  refuses(m, "is not a 22-character IFC GlobalId");
  m = design.model;
  m.connections.push_back({0, 99, ConnectionSource::kPorts, 0});
  refuses(m, "connection 12: component index out of range");
  m = design.model;
  m.connections.push_back({0, 4, ConnectionSource::kPorts, 0});
  refuses(m, "connection 12: the two components have no ports within 1 mm");
  m = design.model;
  m.connections.push_back({3, 3, ConnectionSource::kPorts, 0});
  refuses(m, "connects a component to itself");
  m = design.model;
  m.structure[2].axes(0, 0) = 2.0;
  refuses(m, "structure[2]: axes are not orthonormal");
  m = design.model;
  m.structure[0].half_extents.y() = 0.0;
  refuses(m, "structure[0]: half extents must be > 0");
  m = design.model;
  m.components[0].name = "bad \xff";
  refuses(m, "component 0 name");
  m = design.model;
  m.components[5].section2 = DesignSection{};
  refuses(m, "only round concentric reducers");
  IfcMepDesignInfo info = Info("");
  info.project.origin.x() = NAN;
  auto r = WriteIfc4MepDesign(design.model, info);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("origin is not finite"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::bim
