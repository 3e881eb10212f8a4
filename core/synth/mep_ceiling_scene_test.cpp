#include "core/synth/mep_ceiling_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>

#include "core/bim/ifc_design_reader.h"
#include "core/bim/mep_component_geometry.h"
#include "core/bim/web_ifc_test_util.h"
#include "core/synth/mep_layout.h"
#include "core/synth/mep_scene_builder.h"
#include "core/synth/mep_truth_json.h"
#include "tests/support/test_support.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

MepCeilingOptions SmallScan() {
  MepCeilingOptions o;
  o.target_points = 250'000;
  return o;
}

// One default floor (250k points), built once for the tests that only read it.
const MepCeilingScene& DefaultScene() {
  static const MepCeilingScene scene = [] {
    auto built = BuildMepCeilingScene(SmallScan(), 7);
    EXPECT_TRUE(built.ok()) << built.error().ToString();
    return built.ok() ? std::move(built).value() : MepCeilingScene{};
  }();
  return scene;
}

std::vector<size_t> Count(const MepCeilingScene& s, MepTruthStatus status) {
  std::vector<size_t> out;
  for (size_t i = 0; i < s.truth.size(); ++i) {
    if (s.truth[i].status == status) out.push_back(i);
  }
  return out;
}

std::string RunOf(const std::string& name) { return name.substr(0, name.find(' ')); }

TEST(MepCeilingScene, OptionErrorsNameTheOption) {
  const auto refused = [](MepCeilingOptions o, const std::string& option) {
    auto r = BuildMepCeilingScene(o, 1);
    ASSERT_FALSE(r.ok()) << option;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(option), std::string::npos) << r.error().message;
  };
  MepCeilingOptions o;
  o.width_m = 5.0;
  refused(o, "width_m");
  o = {};
  o.depth_m = NAN;
  refused(o, "depth_m");
  o = {};
  o.storey_height_m = 11;
  refused(o, "storey_height_m");
  o = {};
  o.components = 9;
  refused(o, "components");
  o = {};
  o.min_shift_m = 0.2;
  o.max_shift_m = 0.1;
  refused(o, "min_shift_m");
  o = {};
  o.stations = 0;
  refused(o, "stations");
  o = {};
  o.noise_m = -1;
  refused(o, "noise_m");
  o = {};
  o.target_points = 100;
  refused(o, "target_points");
  o = {};
  o.outlier_fraction = 0.9;
  refused(o, "outlier_fraction");
  o = {};
  o.scan_yaw_deg = INFINITY;
  refused(o, "scan_yaw_deg");
  o = {};
  o.scan_offset.x() = NAN;
  refused(o, "scan_offset");
  o = {};
  o.origin.y() = NAN;
  refused(o, "origin");
}

TEST(MepCeilingScene, OptionsAtTheirLimitsBuildOrRefuseAsInvalid) {
  struct Case {
    double width, depth, storey, max_shift;
    int components, stations;
  };
  for (const Case& c : {Case{6, 6, 2.5, 0.15, 10, 1}, Case{6, 12, 4, 0.15, 30, 2}, Case{30, 8, 10, 0.15, 60, 3},
                        Case{24, 16, 2.5, 0.15, 120, 2}, Case{24, 16, 4, 1.0, 120, 2}, Case{80, 60, 4, 0.0, 400, 4}}) {
    MepCeilingOptions o;
    o.width_m = c.width;
    o.depth_m = c.depth;
    o.storey_height_m = c.storey;
    o.min_shift_m = std::min(o.min_shift_m, c.max_shift);
    o.max_shift_m = c.max_shift;
    o.components = c.components;
    o.stations = c.stations;
    o.target_points = 10'000;
    auto r = BuildMepCeilingScene(o, 21);
    const std::string what = std::to_string(c.width) + " x " + std::to_string(c.depth) + " x " + std::to_string(c.storey);
    if (!r.ok()) {
      EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument) << what << ": " << r.error().ToString();
      continue;
    }
    EXPECT_EQ(Count(*r, MepTruthStatus::kMissing).size(), 1u) << what;
    EXPECT_EQ(Count(*r, MepTruthStatus::kExtra).size(), 4u) << what;
    EXPECT_GT(r->scan.size(), 5'000u) << what;
    EXPECT_LE(r->design.components.size(), static_cast<size_t>(c.components) * 11 / 10) << what;
  }
}

TEST(MepCeilingScene, CancelledByProgress) {
  const Progress cancel([](std::string_view, double) { return false; });
  auto r = BuildMepCeilingScene(SmallScan(), 3, cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

TEST(MepCeilingScene, SameSeedSameSceneOtherSeedAnother) {
  MepCeilingOptions o;
  o.target_points = 20'000;
  o.stations = 2;
  auto a = BuildMepCeilingScene(o, 11), b = BuildMepCeilingScene(o, 11), c = BuildMepCeilingScene(o, 12);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->design_ifc, b->design_ifc);
  EXPECT_EQ(MepTruthToJson(*a, 11, o.origin), MepTruthToJson(*b, 11, o.origin));
  ASSERT_EQ(a->scan.size(), b->scan.size());
  EXPECT_TRUE(a->scan.positions() == b->scan.positions());
  EXPECT_TRUE(a->scan.object_ids() == b->scan.object_ids());
  EXPECT_NE(a->design_ifc, c->design_ifc);
}

TEST(MepCeilingScene, DefaultsGiveFiftyToTwoHundredComponentsOfEveryKind) {
  const MepCeilingScene& s = DefaultScene();
  const size_t n = s.design.components.size();
  EXPECT_GE(n, 50u);
  EXPECT_LE(n, 200u);
  EXPECT_GE(n, 100u);  // about the 120 asked for
  std::map<std::pair<bim::DesignKind, bim::FittingKind>, int> kinds;
  std::set<double> pipe_radii;
  bool equal_tee = false, reducing_tee = false;
  for (const auto& c : s.design.components) {
    ++kinds[{c.kind, c.fitting}];
    if (c.kind == bim::DesignKind::kPipeSegment) pipe_radii.insert(c.section.radius);
    if (c.kind == bim::DesignKind::kPipeFitting && c.fitting == bim::FittingKind::kTee) {
      (c.section2.radius == c.section.radius ? equal_tee : reducing_tee) = true;
    }
  }
  using K = bim::DesignKind;
  using F = bim::FittingKind;
  for (auto key : {std::pair{K::kPipeSegment, F::kNone}, {K::kPipeFitting, F::kElbow}, {K::kPipeFitting, F::kTee},
                   {K::kPipeFitting, F::kReducer}, {K::kDuctSegment, F::kNone}, {K::kDuctFitting, F::kElbow},
                   {K::kDuctFitting, F::kTee}}) {
    EXPECT_GT(kinds[key], 0) << static_cast<int>(key.first) << "/" << static_cast<int>(key.second);
  }
  EXPECT_GE(pipe_radii.size(), 3u);
  EXPECT_TRUE(equal_tee);
  EXPECT_TRUE(reducing_tee);
  // Structure: walls (4 perimeter + core or partition), columns, beams, two slabs, hangers.
  std::map<bim::StructureKind, int> structure;
  for (const auto& e : s.design.structure) ++structure[e.kind];
  EXPECT_GE(structure[bim::StructureKind::kWall], 5);
  EXPECT_GE(structure[bim::StructureKind::kColumn], 4);
  EXPECT_GE(structure[bim::StructureKind::kBeam], 4);
  EXPECT_EQ(structure[bim::StructureKind::kSlab], 2);
  EXPECT_EQ(structure[bim::StructureKind::kOther], 0);  // hangers are in the IFC, not in the structure
  EXPECT_GE(std::count(s.design_ifc.begin(), s.design_ifc.end(), '\n'), 1000);
  size_t hangers = 0;
  for (size_t at = s.design_ifc.find("'hanger'"); at != std::string::npos; at = s.design_ifc.find("'hanger'", at + 1)) {
    ++hangers;
  }
  EXPECT_GE(hangers, 20u);  // IfcBuildingElementProxy rods and struts
}

TEST(MepCeilingScene, EveryDeviationKindAsAsked) {
  const MepCeilingScene& s = DefaultScene();
  ASSERT_EQ(Count(s, MepTruthStatus::kMissing).size(), 1u);
  const size_t missing = Count(s, MepTruthStatus::kMissing)[0];
  EXPECT_EQ(s.truth[missing].fitting, bim::FittingKind::kNone);
  EXPECT_EQ(s.truth[missing].object_id, -1);
  // Extras: the reroute's two elbows and riser, and one standalone segment.
  const auto extra = Count(s, MepTruthStatus::kExtra);
  ASSERT_EQ(extra.size(), 4u);
  int elbows = 0, segments = 0;
  for (size_t i : extra) {
    EXPECT_TRUE(s.truth[i].guid.empty());
    EXPECT_GE(i, s.design.components.size());  // after the design's components
    (s.truth[i].fitting == bim::FittingKind::kElbow ? elbows : segments) += 1;
  }
  EXPECT_EQ(elbows, 2);
  EXPECT_EQ(segments, 2);
  // The rerouted run keeps its GUIDs; its lowered part sits below the design.
  const auto rerouted = Count(s, MepTruthStatus::kRerouted);
  ASSERT_GE(rerouted.size(), 3u);  // the joint's two segments and what lies beyond
  int lowered = 0;
  for (size_t i : rerouted) {
    EXPECT_EQ(s.truth[i].guid, s.design.components[i].guid);
    if (s.truth[i].as_built_end.z() < s.truth[i].design_end.z() - 0.1) ++lowered;
  }
  EXPECT_GE(lowered, 1);
  EXPECT_GE(Count(s, MepTruthStatus::kMoved).size(), 2u);
  EXPECT_GE(Count(s, MepTruthStatus::kAsDesigned).size(), 1u);

  MepCeilingOptions none = SmallScan();
  none.target_points = 20'000;
  none.reroute = none.missing = none.extra = false;
  none.min_shift_m = none.max_shift_m = 0.0;
  auto plain = BuildMepCeilingScene(none, 7);
  ASSERT_TRUE(plain.ok()) << plain.error().ToString();
  EXPECT_EQ(plain->truth.size(), plain->design.components.size());
  for (const auto& t : plain->truth) EXPECT_EQ(t.status, MepTruthStatus::kAsDesigned);
}

TEST(MepCeilingScene, MovedRunsShiftRigidlyWithinBounds) {
  const MepCeilingScene& s = DefaultScene();
  const MepCeilingOptions o = SmallScan();
  std::map<std::string, Vector3d> shift_of_run;
  bool horizontal = false, vertical = false;
  for (size_t i : Count(s, MepTruthStatus::kMoved)) {
    const MepTruthComponent& t = s.truth[i];
    const Vector3d shift = t.as_built_start - t.design_start;
    EXPECT_GE(shift.norm(), o.min_shift_m - 1e-9);
    EXPECT_LE(shift.norm(), o.max_shift_m + 1e-9);
    EXPECT_LT((t.as_built_end - t.design_end - shift).norm(), 1e-9);
    const std::string run = RunOf(s.design.components[i].name);
    if (shift_of_run.count(run)) {
      EXPECT_LT((shift_of_run[run] - shift).norm(), 1e-9) << run;
    }
    shift_of_run[run] = shift;
    horizontal |= std::abs(shift.z()) < 0.5 * shift.norm();
    vertical |= std::abs(shift.z()) > 0.7 * shift.norm();
  }
  EXPECT_GE(shift_of_run.size(), 2u);
  EXPECT_TRUE(horizontal);
  EXPECT_TRUE(vertical);
  for (size_t i : Count(s, MepTruthStatus::kAsDesigned)) {
    EXPECT_EQ(s.truth[i].as_built_start, s.truth[i].design_start);
  }
}

TEST(MepCeilingScene, ScanPointsLieOnTheirAsBuiltSurfaces) {
  const MepCeilingScene& s = DefaultScene();
  const double sigma = SmallScan().noise_m;
  std::map<int32_t, std::vector<Vector3d>> points;
  for (size_t i = 0; i < s.scan.size(); ++i) {
    const int32_t id = s.scan.object_ids()[i];
    if (id >= 0) points[id].push_back(s.scan_to_design * s.scan.GlobalPosition(i));
  }
  int seen = 0, moved_checked = 0;
  for (const MepTruthComponent& t : s.truth) {
    if (t.object_id < 0) continue;
    auto solids = bim::SolidsOf(t.as_built);
    ASSERT_TRUE(solids.ok()) << solids.error().ToString();
    const auto& mine = points[t.object_id];
    if (mine.size() < 20) continue;
    ++seen;
    size_t within = 0;
    double worst = 0.0, design_mean = 0.0, built_mean = 0.0;
    for (const Vector3d& p : mine) {
      const double d = bim::DistanceToSolids(*solids, p);
      built_mean += d / mine.size();
      within += d < 3 * sigma + 5e-4 ? 1 : 0;
      worst = std::max(worst, d);
    }
    EXPECT_GE(within, 0.98 * mine.size()) << t.as_built.name;
    EXPECT_LT(worst, 7 * sigma + 1e-3) << t.as_built.name;
    const Vector3d back = t.design_start - t.as_built_start;
    const Vector3d axis = (t.as_built_end - t.as_built_start).normalized();
    if (t.status == MepTruthStatus::kMoved && t.fitting == bim::FittingKind::kNone &&
        t.section.shape == bim::SectionShape::kRound && (back - back.dot(axis) * axis).norm() > 0.01) {
      // ...and not where the design has it (a shift along its axis keeps a
      // pipe's points on the designed cylinder, a duct's faces slide in
      // their planes: only round pipes moved across their axis tell).
      bim::DesignComponent designed = t.as_built;
      designed.start += back;
      designed.end += back;
      for (auto& port : designed.ports) port.position += back;
      auto design_solids = bim::SolidsOf(designed);
      ASSERT_TRUE(design_solids.ok());
      for (const Vector3d& p : mine) design_mean += bim::DistanceToSolids(*design_solids, p) / mine.size();
      EXPECT_GT(design_mean, std::max(3.0 * built_mean, 0.1 * (back - back.dot(axis) * axis).norm()))
          << t.as_built.name;
      ++moved_checked;
    }
  }
  EXPECT_GE(seen, 0.6 * static_cast<double>(s.truth.size()));  // most components are seen
  EXPECT_GE(moved_checked, 3);
}

TEST(MepCeilingScene, NoiseFreePointsLieWithinAMillimetreOfTheTruthAtGeoreferencedCoordinates) {
  // Float offsets, the scanner frame's large translation and the truth's
  // global coordinates together keep 1 mm: with no range noise every point
  // of a component is within 1 mm of its as-built surface.
  MepCeilingOptions o;
  o.target_points = 60'000;
  o.stations = 3;
  o.noise_m = 0.0;
  o.outlier_fraction = 0.0;
  o.origin = Vector3d(512345.678, 4098765.432, 321.5);
  auto s = BuildMepCeilingScene(o, 5);
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  std::map<int32_t, const MepTruthComponent*> by_object;
  for (const auto& t : s->truth) by_object[t.object_id] = &t;
  std::map<int32_t, bim::ComponentSolids> solids;
  size_t checked = 0;
  double worst = 0.0;
  for (size_t i = 0; i < s->scan.size(); ++i) {
    const int32_t id = s->scan.object_ids()[i];
    if (id < 0 || !by_object.count(id)) continue;
    if (!solids.count(id)) solids[id] = bim::SolidsOf(by_object[id]->as_built).value();
    worst = std::max(worst, bim::DistanceToSolids(solids[id], s->scan_to_design * s->scan.GlobalPosition(i)));
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_LT(worst, 1e-3);
  RecordProperty("worst_um", std::to_string(static_cast<int>(worst * 1e6)));
  EXPECT_GT(s->scan.origin().x(), 500000.0);
}

TEST(MepCeilingScene, ClassesAndObjectIdsAgree) {
  const MepCeilingScene& s = DefaultScene();
  ASSERT_EQ(s.point_class.size(), s.scan.size());
  ASSERT_EQ(s.scan.labels().size(), s.scan.size());
  std::map<int32_t, bim::ScanClass> component_class;
  for (const auto& t : s.truth) {
    if (t.object_id >= 0) component_class[t.object_id] = ScanClassOf(t.as_built);
  }
  std::map<bim::ScanClass, size_t> counts;
  for (size_t i = 0; i < s.scan.size(); ++i) {
    const bim::ScanClass c = s.point_class[i];
    ++counts[c];
    EXPECT_EQ(s.scan.labels()[i], static_cast<int32_t>(c));
    const int32_t id = s.scan.object_ids()[i];
    if (id < 0) {
      EXPECT_EQ(c, bim::ScanClass::kOther);
    } else if (component_class.count(id)) {
      EXPECT_EQ(c, component_class[id]);
    } else {
      EXPECT_TRUE(c == bim::ScanClass::kStructure || c == bim::ScanClass::kOther);
    }
  }
  for (bim::ScanClass c : bim::kAllScanClasses) EXPECT_GT(counts[c], 0u) << bim::ScanClassName(c);
  EXPECT_GT(counts[bim::ScanClass::kStructure], counts[bim::ScanClass::kPipe]);  // a room is mostly walls
  // About the points asked for.
  EXPECT_GT(s.scan.size(), 0.8 * SmallScan().target_points);
  EXPECT_LT(s.scan.size(), 1.25 * SmallScan().target_points);
}

TEST(MepCeilingScene, InstalledComponentsClearTheStructureAndEachOther) {
  const MepCeilingScene& s = DefaultScene();
  std::vector<Eigen::AlignedBox3d> structure;
  for (const auto& e : s.design.structure) {
    if (e.kind == bim::StructureKind::kWall || e.kind == bim::StructureKind::kColumn ||
        e.kind == bim::StructureKind::kBeam) {
      structure.push_back(BoxOf(e));
    }
  }
  std::vector<std::pair<std::string, Eigen::AlignedBox3d>> installed;
  for (const auto& t : s.truth) {
    if (t.status == MepTruthStatus::kMissing) continue;
    auto solids = bim::SolidsOf(t.as_built);
    ASSERT_TRUE(solids.ok());
    const Eigen::AlignedBox3d box = bim::BoundsOf(*solids);
    for (const auto& b : structure) EXPECT_FALSE(b.intersects(box)) << t.as_built.name;
    installed.emplace_back(t.as_built.name.empty() ? "?" : RunOf(t.as_built.name), box);
  }
  // Different runs never touch (the extra segment is its own run).
  for (size_t i = 0; i < installed.size(); ++i) {
    for (size_t k = i + 1; k < installed.size(); ++k) {
      if (installed[i].first == installed[k].first) continue;
      EXPECT_FALSE(installed[i].second.intersects(installed[k].second)) << installed[i].first << " / " << installed[k].first;
    }
  }
}

TEST(MepCeilingScene, ColumnLayoutHasNoMirrorOrHalfTurnSymmetry) {
  const MepCeilingScene& s = DefaultScene();
  const MepCeilingOptions o = SmallScan();
  std::vector<Vector3d> features;  // column and wall centres, local
  for (const auto& e : s.design.structure) {
    if (e.kind == bim::StructureKind::kColumn || e.kind == bim::StructureKind::kWall) {
      features.push_back(e.centre - o.origin);
    }
  }
  ASSERT_GE(features.size(), 9u);
  const Vector3d centre(0.5 * o.width_m, 0.5 * o.depth_m, 0.0);
  // For each symmetry of the floor rectangle, some feature has no partner.
  for (const Eigen::Vector2d& flip : {Eigen::Vector2d(-1, 1), Eigen::Vector2d(1, -1), Eigen::Vector2d(-1, -1)}) {
    double worst = 0.0;
    for (const Vector3d& f : features) {
      const Vector3d image = centre + Vector3d(flip.x() * (f.x() - centre.x()), flip.y() * (f.y() - centre.y()), f.z());
      double nearest = 1e9;
      for (const Vector3d& g : features) nearest = std::min(nearest, (g - image).norm());
      worst = std::max(worst, nearest);
    }
    EXPECT_GT(worst, 0.5) << flip.transpose();
  }
}

TEST(MepCeilingScene, DesignConnectionsMakeOneGraphPerRun) {
  const bim::DesignModel& d = DefaultScene().design;
  std::vector<int> parent(d.components.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  };
  for (const auto& c : d.connections) {
    EXPECT_GT(c.rel_step_id, 0);
    EXPECT_EQ(c.source, bim::ConnectionSource::kPorts);
    EXPECT_EQ(RunOf(d.components[static_cast<size_t>(c.a)].name), RunOf(d.components[static_cast<size_t>(c.b)].name));
    parent[static_cast<size_t>(find(c.a))] = find(c.b);
  }
  std::map<std::string, std::set<int>> roots_of_run;
  for (size_t i = 0; i < d.components.size(); ++i) {
    roots_of_run[RunOf(d.components[i].name)].insert(find(static_cast<int>(i)));
    EXPECT_GT(d.components[i].step_id, 0);
    EXPECT_GE(d.components[i].ports.size(), 2u);
  }
  EXPECT_GE(roots_of_run.size(), 4u);
  for (const auto& [run, roots] : roots_of_run) EXPECT_EQ(roots.size(), 1u) << run;
  // A tree per run: connections = components - 1.
  std::map<std::string, int> components, connections;
  for (const auto& c : d.components) ++components[RunOf(c.name)];
  for (const auto& c : d.connections) ++connections[RunOf(d.components[static_cast<size_t>(c.a)].name)];
  for (const auto& [run, n] : components) EXPECT_EQ(connections[run], n - 1) << run;
}

TEST(MepCeilingScene, GeoreferencedCoordinatesKeepAMillimetre) {
  const MepCeilingScene& s = DefaultScene();
  const MepCeilingOptions o = SmallScan();
  // The scan is in its own frame: far from the design until transformed.
  EXPECT_GT((s.scan.origin() - o.origin).norm(), 1.0);
  // Floor points (the floor slab is the first structural object; its top is
  // at the origin's height) after scan_to_design.
  int floor_points = 0;
  double worst = 0.0;
  for (size_t i = 0; i < s.scan.size(); ++i) {
    if (s.scan.object_ids()[i] != 0) continue;
    const Vector3d p = s.scan_to_design * s.scan.GlobalPosition(i);
    ++floor_points;
    worst = std::max(worst, std::abs(p.z() - o.origin.z()));
  }
  EXPECT_GT(floor_points, 1000);
  EXPECT_LT(worst, 6 * o.noise_m + 1e-3);
  // The design is global, the IFC local to the origin: no 500000 in a point.
  EXPECT_GT(s.design.components[0].start.x(), o.origin.x() - 1.0);
  size_t large = 0;
  for (size_t at = s.design_ifc.find("500000."); at != std::string::npos; at = s.design_ifc.find("500000.", at + 1)) {
    ++large;
  }
  EXPECT_EQ(large, 1u);  // the site's placement only
}

TEST(MepCeilingScene, WebIfcReadsTheDesignWithItsGuidsPortsAndConnections) {
  REQUIRE_WEB_IFC();
  const MepCeilingScene& s = DefaultScene();
  asbuilt::testing::TempDir dir;
  asbuilt::testing::WriteFile(dir.File("design.ifc"), s.design_ifc);
  const nlohmann::json seen = bim::testing::RunWebIfcScript("read_mep_ifc.js", dir.File("design.ifc"), dir);
  ASSERT_FALSE(seen.is_null());
  size_t ports = 0;
  for (const auto& c : s.design.components) ports += c.ports.size();
  const auto& n = seen["counts"];
  EXPECT_EQ(n["IfcPipeSegment"].get<size_t>() + n["IfcPipeFitting"].get<size_t>() + n["IfcDuctSegment"].get<size_t>() +
                n["IfcDuctFitting"].get<size_t>(),
            s.design.components.size());
  EXPECT_EQ(n["IfcDistributionPort"].get<size_t>(), ports);
  EXPECT_EQ(n["IfcRelConnectsPorts"].get<size_t>(), s.design.connections.size());
  std::set<std::string> guids;
  for (const auto& e : seen["elements"]) guids.insert(e["globalId"].get<std::string>());
  for (const auto& c : s.design.components) EXPECT_TRUE(guids.count(c.guid)) << c.name;
  for (const auto& e : s.design.structure) EXPECT_TRUE(guids.count(e.guid));
}

TEST(MepCeilingScene, TheProjectsIfcReaderGivesBackTheSceneDesign) {
  const MepCeilingScene& s = DefaultScene();
  auto file = bim::Step21File::Parse(s.design_ifc, "design.ifc");
  ASSERT_TRUE(file.ok()) << file.error().ToString();
  auto read = bim::ReadIfcDesign(*file);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  const bim::DesignModel& d = s.design;
  EXPECT_EQ(read->schema, "IFC4");
  ASSERT_EQ(read->components.size(), d.components.size());
  std::map<std::string, const bim::DesignComponent*> by_guid;
  for (const auto& c : read->components) by_guid[c.guid] = &c;
  for (const auto& c : d.components) {
    ASSERT_TRUE(by_guid.count(c.guid)) << c.name;
    const bim::DesignComponent& r = *by_guid[c.guid];
    EXPECT_EQ(r.step_id, c.step_id) << c.name;
    EXPECT_EQ(r.kind, c.kind) << c.name;
    EXPECT_EQ(r.fitting, c.fitting) << c.name;
    EXPECT_EQ(r.section.shape, c.section.shape) << c.name;
    EXPECT_NEAR(r.section.radius, c.section.radius, 1e-9) << c.name;
    EXPECT_NEAR(r.section.width, c.section.width, 1e-9) << c.name;
    EXPECT_LT((r.start - c.start).norm(), 1e-3) << c.name;
    EXPECT_LT((r.end - c.end).norm(), 1e-3) << c.name;
    ASSERT_EQ(r.ports.size(), c.ports.size()) << c.name;
    for (size_t k = 0; k < c.ports.size(); ++k) {
      EXPECT_EQ(r.ports[k].step_id, c.ports[k].step_id);
      EXPECT_LT((r.ports[k].position - c.ports[k].position).norm(), 1e-6);
    }
  }
  EXPECT_EQ(read->connections.size(), d.connections.size());
  for (const auto& c : read->connections) EXPECT_EQ(c.source, bim::ConnectionSource::kPorts);
  EXPECT_EQ(read->structure.size(), d.structure.size());  // walls, columns, beams, slabs; hangers are proxies
}

TEST(MepCeilingScene, TruthJsonHoldsEveryComponentAndTheTransform) {
  const MepCeilingScene& s = DefaultScene();
  const nlohmann::json j = nlohmann::json::parse(MepTruthToJson(s, 7, SmallScan().origin));
  EXPECT_EQ(j["schema"], kMepTruthSchema);
  ASSERT_EQ(j["components"].size(), s.truth.size());
  EXPECT_EQ(j["status_counts"]["missing"], 1);
  EXPECT_EQ(j["status_counts"]["extra"], 4);
  size_t total = 0;
  for (const auto& [name, n] : j["class_points"].items()) total += n.get<size_t>();
  EXPECT_EQ(total, s.scan.size());
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_EQ(j["scan_to_design"][r][c].get<double>(), s.scan_to_design.matrix()(r, c));
  }
  for (size_t i = 0; i < s.truth.size(); ++i) {
    EXPECT_EQ(j["components"][i]["guid"], s.truth[i].guid);
    EXPECT_EQ(j["components"][i]["as_built"]["start"][0].get<double>(), s.truth[i].as_built_start.x());
  }
}

}  // namespace
}  // namespace asbuilt::synth
