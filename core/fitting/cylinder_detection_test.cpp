#include "core/fitting/cylinder_detection.h"

#include <gtest/gtest.h>

#include "core/fitting/rack_test_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "core/catalog/pipe_catalog.h"
#include "core/fitting/catalog_snap.h"
#include "core/fitting/cylinder_refine.h"
#include "core/fitting/fitting_test_scenes.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/surface_preparation.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/scan_result.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;
using fitting_testing::CylinderPoints;
using fitting_testing::PlanePoints;
using fitting_testing::SampleSpec;
using fitting_testing::ToCloud;

constexpr double kPi = std::numbers::pi;

using fitting_testing::Max;
using fitting_testing::Median;

// A scanned rack as the fit_pipes job sees it (rack_test_scene.h: TLS scan
// with 2 mm range noise, 10 % outliers, clutter, columns in front, then the
// job's PrepareSurfaces, a k-d tree and the measured scale), shared with
// the other fitting tests of this binary.
using Rack = fitting_testing::ScannedRackScene;
const Rack& ScannedRack(uint64_t seed) { return fitting_testing::ScannedRack(seed); }

struct RackOutcome {
  int pipes = 0;          // straight pipes NPS 1/2..24 the scan sees well
  int found = 0;          // of those, matched by exactly one detection
  int missed = 0, duplicated = 0;
  int on_planes = 0;      // detections whose inliers are mostly wall/floor/steel
  int on_fittings = 0;    // mostly an elbow, reducer or flange
  int unmatched = 0;      // match no truth pipe at all
  int nominal_right = 0;
  std::vector<double> radius_mm, axis_deg;
  std::vector<std::string> notes;
};

struct LocalPipe {
  const synth::ObjectTruth* object;
  Cylinder axis;  // local coordinates, point = start centre
  double length;
  size_t points;
};

// A detection is one of a truth pipe (or tee run/branch) when their axes are
// within 2 deg, its mid point within half a radius of the truth axis, and
// its extent overlaps the truth's.
bool Matches(const DetectedCylinder& d, const Cylinder& axis, double length) {
  if (AxisAngleDeg(d.cylinder.direction, axis.direction) > 2.0) return false;
  const Vector3d mid = AxisPoint(d.cylinder, 0.5 * (d.start_t + d.end_t));
  if (DistanceToAxis(axis, mid) > 0.5 * axis.radius) return false;
  const double a = AxisParameter(axis, AxisPoint(d.cylinder, d.start_t));
  const double b = AxisParameter(axis, AxisPoint(d.cylinder, d.end_t));
  return std::max(a, b) > 0.0 && std::min(a, b) < length;
}

RackOutcome Evaluate(const Rack& rack, const std::vector<DetectedCylinder>& found, size_t min_points) {
  RackOutcome e;
  const PointCloud& cloud = rack.cloud;
  std::map<int32_t, size_t> points_of;
  for (int32_t id : cloud.object_ids()) ++points_of[id];
  std::vector<LocalPipe> pipes, runs;  // pipes to find; every straight truth cylinder (tees too)
  for (const auto& o : rack.truth.objects) {
    auto add = [&](const synth::CylinderTruth& c, std::vector<LocalPipe>& to) {
      to.push_back({&o, Cylinder{c.axis_point - cloud.origin(), c.direction, c.radius}, c.length, points_of[o.id]});
    };
    if (o.type == synth::ObjectType::kPipe && o.cylinder) {
      add(*o.cylinder, runs);
      const auto* size = catalog::DefaultPipeCatalog().FindNominal(o.cylinder->nominal, o.cylinder->standard);
      if (size && size->nominal_size_m >= 0.5 * 0.0254 - 1e-9 && size->nominal_size_m <= 24 * 0.0254 + 1e-9 &&
          points_of[o.id] >= min_points) {
        add(*o.cylinder, pipes);
      }
    }
    if (o.type == synth::ObjectType::kTee && o.tee) {
      add(o.tee->run, runs);
      add(o.tee->branch, runs);
    }
  }
  for (const auto& d : found) {
    // The object most of its inliers belong to says what it sits on.
    std::map<int32_t, size_t> votes;
    for (uint32_t i : d.inliers) ++votes[cloud.object_ids()[i]];
    int32_t majority = synth::kNoObject;
    size_t most = 0;
    for (auto [id, n] : votes) {
      if (id != synth::kNoObject && n > most) most = n, majority = id;
    }
    const auto* object = rack.truth.Object(majority);
    const auto type = object ? object->type : synth::ObjectType::kClutter;
    char shape[160];
    std::snprintf(shape, sizeof shape, " (r %.1f mm, %.2f m, %.0f deg, %zu points)", d.cylinder.radius * 1e3,
                  d.end_t - d.start_t, d.arc_deg, d.inliers.size());
    const std::string what = (object ? object->name : std::string("nothing")) + shape;
    if (type == synth::ObjectType::kWall || type == synth::ObjectType::kFloor || type == synth::ObjectType::kBeam ||
        type == synth::ObjectType::kColumn || type == synth::ObjectType::kClutter ||
        type == synth::ObjectType::kSupport) {
      ++e.on_planes;
      e.notes.push_back("a cylinder on " + what);
    }
    if (type == synth::ObjectType::kElbow || type == synth::ObjectType::kReducer ||
        type == synth::ObjectType::kFlange) {
      ++e.on_fittings;
      e.notes.push_back("a cylinder on " + what);
    }
    bool any = false;
    for (const auto& r : runs) any = any || Matches(d, r.axis, r.length);
    if (!any) {
      ++e.unmatched;
      e.notes.push_back("a cylinder matching no truth pipe, mostly on " + what);
    }
  }
  for (const auto& p : pipes) {
    ++e.pipes;
    std::vector<const DetectedCylinder*> hits;
    for (const auto& d : found) {
      if (Matches(d, p.axis, p.length)) hits.push_back(&d);
    }
    if (hits.size() != 1) {
      ++(hits.empty() ? e.missed : e.duplicated);
      e.notes.push_back((hits.empty() ? "missed " : "duplicated ") + p.object->name + " (NPS " +
                        p.object->cylinder->nominal + ", " + std::to_string(p.points) + " points)");
      continue;
    }
    ++e.found;
    const DetectedCylinder& d = *hits.front();
    e.radius_mm.push_back(std::abs(d.cylinder.radius - p.axis.radius) * 1e3);
    e.axis_deg.push_back(AxisAngleDeg(d.cylinder.direction, p.axis.direction));
    auto snap = SnapToCatalog(d.cylinder.radius);
    if (snap.ok() && snap->snapped() && snap->size->nominal == p.object->cylinder->nominal) ++e.nominal_right;
  }
  return e;
}

// Detections on a rack with the default options, cached (the determinism
// test compares a single-threaded run with it).
const std::vector<DetectedCylinder>& DetectedOn(const Rack& rack, CylinderDetectionReport* report = nullptr) {
  static std::map<const Rack*, std::pair<std::vector<DetectedCylinder>, CylinderDetectionReport>> cache;
  auto it = cache.find(&rack);
  if (it == cache.end()) {
    CylinderDetectionReport r;
    auto found = DetectCylinders(rack.cloud, *rack.tree, rack.scale, {}, {}, {}, &r);
    EXPECT_TRUE(found.ok()) << found.error().ToString();
    it = cache.emplace(&rack, std::make_pair(found.ok() ? *found : std::vector<DetectedCylinder>{}, r)).first;
  }
  if (report) *report = it->second.second;
  return it->second.first;
}

void Record(const RackOutcome& e, const CylinderDetectionReport& report, size_t cylinders) {
  ::testing::Test::RecordProperty("pipes", e.pipes);
  ::testing::Test::RecordProperty("found", e.found);
  ::testing::Test::RecordProperty("cylinders", static_cast<int>(cylinders));
  ::testing::Test::RecordProperty("nominal_right", e.nominal_right);
  ::testing::Test::RecordProperty("radius_mm_median", std::to_string(Median(e.radius_mm)));
  ::testing::Test::RecordProperty("radius_mm_max", std::to_string(Max(e.radius_mm)));
  ::testing::Test::RecordProperty("axis_deg_median", std::to_string(Median(e.axis_deg)));
  ::testing::Test::RecordProperty("axis_deg_max", std::to_string(Max(e.axis_deg)));
  ::testing::Test::RecordProperty("candidates", static_cast<int>(report.candidates));
  ::testing::Test::RecordProperty("planes", static_cast<int>(report.planes));
  ::testing::Test::RecordProperty("rejected", static_cast<int>(report.rejected));
  ::testing::Test::RecordProperty("merged", static_cast<int>(report.merged));
}

// A scanned rack: every straight pipe NPS 1/2..24 with at least 1500 points
// is found by exactly one cylinder, no cylinder lies on a wall, the floor,
// steel or clutter, none on an elbow, reducer or flange, none matches no
// pipe. (Two pipes joined by a flange on one line are one cylinder: it
// matches both.)
TEST(CylinderDetectionRack, EveryWellSeenPipeOnceNoneOnPlanesOrFittings) {
  const Rack& rack = ScannedRack(3);
  ASSERT_FALSE(rack.cloud.empty()) << "rack did not build, scan or prepare";
  CylinderDetectionReport report;
  const auto& found = DetectedOn(rack, &report);
  const RackOutcome e = Evaluate(rack, found, 1500);
  Record(e, report, found.size());
  std::string notes;
  for (const auto& n : e.notes) notes += n + "\n";
  EXPECT_GE(e.pipes, 12) << notes;
  EXPECT_EQ(e.found, e.pipes) << notes;
  EXPECT_EQ(e.duplicated, 0) << notes;
  EXPECT_EQ(e.on_planes, 0) << notes;
  EXPECT_EQ(e.on_fittings, 0) << notes;
  EXPECT_EQ(e.unmatched, 0) << notes;
  for (const auto& d : found) {
    EXPECT_LT(d.start_t, d.end_t);
    EXPECT_FALSE(d.segments.empty());
    EXPECT_TRUE(std::is_sorted(d.inliers.begin(), d.inliers.end()));
    EXPECT_GE(d.inliers.size(), report.min_inliers);
    EXPECT_TRUE(d.verdict.confident || d.verdict.flagged()) << d.verdict.reason;
  }
}

TEST(CylinderDetectionRack, RadiusAxisAndNominalSizeAgainstTruth) {
  const Rack& rack = ScannedRack(3);
  ASSERT_FALSE(rack.cloud.empty());
  CylinderDetectionReport report;
  const auto& found = DetectedOn(rack, &report);
  const RackOutcome e = Evaluate(rack, found, 1500);
  Record(e, report, found.size());
  ASSERT_GE(e.found, 12);
  // Measured (docs/algorithms-fitting-auto.md): radius median 0.69 mm / max
  // 1.7 mm, axis median 0.002 / max 0.01 deg, 14 of 14 nominal sizes right.
  // Small changes of the detection moved the max between 1.4 and 3.7 mm:
  // the worst pipes are seen over 48-80 deg arcs only, whose radius is
  // poorly determined (mixed pixels at the silhouette pull it in).
  EXPECT_LE(Median(e.radius_mm), 1.5);
  EXPECT_LE(Max(e.radius_mm), 4.0);
  EXPECT_LE(Median(e.axis_deg), 0.1);
  EXPECT_LE(Max(e.axis_deg), 0.3);
  EXPECT_GE(e.nominal_right, e.found * 9 / 10);
}

// The same cylinders, bit for bit, single-threaded as with every core.
TEST(CylinderDetectionRack, DeterministicAndIndependentOfThreads) {
  const Rack& rack = ScannedRack(3);
  ASSERT_FALSE(rack.cloud.empty());
  const auto& all_cores = DetectedOn(rack);
  CylinderDetectionOptions one;
  one.threads = 1;
  auto single = DetectCylinders(rack.cloud, *rack.tree, rack.scale, {}, one);
  ASSERT_TRUE(single.ok()) << single.error().ToString();
  ASSERT_EQ(single->size(), all_cores.size());
  for (size_t k = 0; k < all_cores.size(); ++k) {
    EXPECT_EQ((*single)[k].cylinder.point, all_cores[k].cylinder.point);
    EXPECT_EQ((*single)[k].cylinder.direction, all_cores[k].cylinder.direction);
    EXPECT_EQ((*single)[k].cylinder.radius, all_cores[k].cylinder.radius);
    EXPECT_EQ((*single)[k].inliers, all_cores[k].inliers);
    EXPECT_EQ((*single)[k].start_t, all_cores[k].start_t);
  }
}

// --- Small generated scenes (no scan): exact truth, fast ------------------

SampleSpec Spec(uint64_t seed, double outliers = 0.0) {
  SampleSpec s;
  s.spacing = 0.006;
  s.noise = 0.001;
  s.outliers = outliers;
  s.seed = seed;
  return s;
}

void Append(PointCloud& cloud, const std::vector<Eigen::Vector3f>& pts) {
  cloud.positions().insert(cloud.positions().end(), pts.begin(), pts.end());
}

struct Scene {
  PointCloud cloud;
  std::unique_ptr<KdTree> tree;
  CloudScale scale;
};

Scene Prepared(PointCloud cloud) {
  Scene s;
  s.cloud = std::move(cloud);
  s.tree = std::make_unique<KdTree>(s.cloud.positions());
  s.scale = EstimateCloudScale(s.cloud, *s.tree).value();
  return s;
}

// Two pipes in front of a wall above a floor, an elbow (quarter torus) on
// its own, 3 % outliers; the cloud has no normals (the detection estimates them).
const Scene& PipesWallFloorElbow() {
  static const Scene scene = [] {
    PointCloud cloud;
    Append(cloud, CylinderPoints(Vector3d(0, 0, 1.0), Vector3d::UnitX(), 0.0572, 3.0, 0.0, kPi, Spec(1, 0.03)));
    Append(cloud, CylinderPoints(Vector3d(0, 0.25, 1.5), Vector3d(1, 0, 0.02).normalized(), 0.1095, 3.0, 0.0, kPi,
                                 Spec(2, 0.03)));
    SampleSpec coarse = Spec(3);
    coarse.spacing = 0.012;  // walls need no more, and keep the test fast
    Append(cloud, PlanePoints(Vector3d(0, 0.6, 1.5), Vector3d::UnitY(), 1.5, coarse));
    coarse.seed = 4;
    Append(cloud, PlanePoints(Vector3d(0, 0, 0), Vector3d::UnitZ(), 1.5, coarse));
    Append(cloud, fitting_testing::TorusPoints(Vector3d(-1.0, -0.8, 0.8), 0.15, 0.0445, 0.0, 0.5 * kPi, -0.5 * kPi,
                                               0.5 * kPi, Spec(5)));
    return Prepared(std::move(cloud));
  }();
  return scene;
}

TEST(CylinderDetection, TwoPipesBesideAWallAFloorAndAnElbow) {
  const Scene& s = PipesWallFloorElbow();
  CylinderDetectionReport report;
  auto r = DetectCylinders(s.cloud, *s.tree, s.scale, {}, {}, {}, &report);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_GE(report.planes, 2u);  // the wall and the floor were claimed by planes
  const Cylinder small{Vector3d(0, 0, 1.0), Vector3d::UnitX(), 0.0572};
  const Cylinder large{Vector3d(0, 0.25, 1.5), Vector3d(1, 0, 0.02).normalized(), 0.1095};
  for (const auto& d : *r) {
    const Cylinder& truth = d.cylinder.radius < 0.08 ? small : large;
    EXPECT_NEAR(d.cylinder.radius, truth.radius, 0.0005);
    EXPECT_LT(AxisAngleDeg(d.cylinder.direction, truth.direction), 0.1);
    EXPECT_LT(DistanceToAxis(truth, d.cylinder.point), 0.001);
    // Trimmed to the 3 m it was sampled on.
    EXPECT_NEAR(d.end_t - d.start_t, 3.0, 0.03);
    EXPECT_TRUE(d.verdict.confident) << d.verdict.reason;
    EXPECT_LT(d.rms, 0.002);
  }
  EXPECT_NE(std::abs((*r)[0].cylinder.radius - (*r)[1].cylinder.radius), 0.0);
}

TEST(CylinderDetection, SameResultForTheSameSeedAndAnyThreadCount) {
  const Scene& s = PipesWallFloorElbow();
  CylinderDetectionOptions one, four;
  one.threads = 1;
  four.threads = 4;
  auto a = DetectCylinders(s.cloud, *s.tree, s.scale, {}, one);
  auto b = DetectCylinders(s.cloud, *s.tree, s.scale, {}, four);
  auto c = DetectCylinders(s.cloud, *s.tree, s.scale, {}, four);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->size(), b->size());
  ASSERT_EQ(b->size(), c->size());
  for (size_t k = 0; k < a->size(); ++k) {
    EXPECT_EQ((*a)[k].cylinder.point, (*b)[k].cylinder.point);
    EXPECT_EQ((*a)[k].cylinder.radius, (*b)[k].cylinder.radius);
    EXPECT_EQ((*a)[k].inliers, (*b)[k].inliers);
    EXPECT_EQ((*b)[k].inliers, (*c)[k].inliers);
  }
}

// A region: only the points of the small pipe (and the wall around it).
TEST(CylinderDetection, ARegionLimitsTheSearch) {
  const Scene& s = PipesWallFloorElbow();
  std::vector<uint32_t> region;
  for (uint32_t i = 0; i < s.cloud.size(); ++i) {
    const Eigen::Vector3f& p = s.cloud.positions()[i];
    if (p.z() > 0.85f && p.z() < 1.15f && p.y() < 0.1f) region.push_back(i);
  }
  auto r = DetectCylinders(s.cloud, *s.tree, s.scale, region);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->size(), 1u);
  EXPECT_NEAR((*r)[0].cylinder.radius, 0.0572, 0.0005);
  for (uint32_t i : (*r)[0].inliers) EXPECT_TRUE(std::binary_search(region.begin(), region.end(), i));
}

// A pipe whose middle is hidden (a column in front) comes back as one
// cylinder with two segments, not as two cylinders.
TEST(CylinderDetection, APipeCutInTwoByAShadowIsOneCylinder) {
  const Vector3d dir = Vector3d(1, 0.2, 0).normalized();
  PointCloud cloud;
  Append(cloud, CylinderPoints(Vector3d::Zero(), dir, 0.0445, 2.0, 0.0, kPi, Spec(6)));
  Append(cloud, CylinderPoints(Vector3d::Zero() + 2.6 * dir, dir, 0.0445, 2.0, 0.0, kPi, Spec(7)));
  const Scene s = Prepared(std::move(cloud));
  CylinderDetectionReport report;
  auto r = DetectCylinders(s.cloud, *s.tree, s.scale, {}, {}, {}, &report);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->size(), 1u) << "merged " << report.merged;
  const DetectedCylinder& d = (*r)[0];
  EXPECT_NEAR(d.cylinder.radius, 0.0445, 0.0005);
  ASSERT_EQ(d.segments.size(), 2u);
  EXPECT_NEAR(d.segments[0].end - d.segments[0].start, 2.0, 0.03);
  EXPECT_NEAR(d.segments[1].start - d.segments[0].end, 0.6, 0.03);
  EXPECT_NEAR(d.end_t - d.start_t, 4.6, 0.05);
}

TEST(CylinderDetection, OnePlaneGivesNoCylinder) {
  PointCloud cloud;
  SampleSpec coarse = Spec(8, 0.05);
  coarse.spacing = 0.012;
  Append(cloud, PlanePoints(Vector3d(1, 2, 0.5), Vector3d(0.1, 0.2, 1).normalized(), 1.5, coarse));
  const Scene s = Prepared(std::move(cloud));
  CylinderDetectionReport report;
  auto r = DetectCylinders(s.cloud, *s.tree, s.scale, {}, {}, {}, &report);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_TRUE(r->empty());
  EXPECT_GE(report.planes, 1u);
}

// An elbow alone: bent, so no straight cylinder comes back for it.
TEST(CylinderDetection, AnElbowAloneGivesNoStraightPipe) {
  PointCloud cloud;
  Append(cloud, fitting_testing::TorusPoints(Vector3d::Zero(), 0.1715, 0.0572, 0.0, 0.5 * kPi, -0.5 * kPi, 0.5 * kPi,
                                             Spec(9)));
  const Scene s = Prepared(std::move(cloud));
  auto r = DetectCylinders(s.cloud, *s.tree, s.scale);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  for (const auto& d : *r) EXPECT_LT(d.end_t - d.start_t, 0.15) << "r " << d.cylinder.radius;
  EXPECT_TRUE(r->empty());
}

TEST(CylinderDetection, TooFewPointsGiveNoCylinder) {
  PointCloud cloud;
  for (int i = 0; i < 50; ++i) cloud.positions().emplace_back(0.01f * i, 0.0f, 0.0f);
  cloud.positions().emplace_back(0.0f, 0.01f, 0.0f);
  const KdTree tree(cloud.positions());
  auto r = DetectCylinders(cloud, tree, CloudScale{0.01, 0.001, 50});
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_TRUE(r->empty());
}

TEST(CylinderDetection, BadInputIsATypedErrorNamingTheProblem) {
  const Scene& s = PipesWallFloorElbow();
  PointCloud empty;
  const KdTree empty_tree(empty.positions());
  auto r = DetectCylinders(empty, empty_tree, s.scale);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos);

  PointCloud nan = s.cloud;
  nan.positions()[7] = Eigen::Vector3f(NAN, 0, 0);
  const KdTree nan_tree(nan.positions());
  r = DetectCylinders(nan, nan_tree, s.scale);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(r.error().message.find("point 7"), std::string::npos) << r.error().message;

  const uint32_t outside[] = {1, 2, 999999999};
  r = DetectCylinders(s.cloud, *s.tree, s.scale, outside);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(r.error().message.find("999999999"), std::string::npos);

  r = DetectCylinders(s.cloud, empty_tree, s.scale);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("tree"), std::string::npos);
  r = DetectCylinders(s.cloud, *s.tree, CloudScale{0.0, 0.001, 1});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("scale.spacing"), std::string::npos);
  r = DetectCylinders(s.cloud, *s.tree, CloudScale{0.005, NAN, 1});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("scale.noise"), std::string::npos);

  struct Case {
    const char* field;
    void (*set)(CylinderDetectionOptions&);
  };
  const Case cases[] = {
      {"min_radius_m", [](CylinderDetectionOptions& o) { o.min_radius_m = -1; }},
      {"max_radius_m", [](CylinderDetectionOptions& o) { o.max_radius_m = NAN; }},
      {"min_radius_m", [](CylinderDetectionOptions& o) { o.min_radius_m = 0.5, o.max_radius_m = 0.1; }},
      {"min_inliers", [](CylinderDetectionOptions& o) { o.min_inliers = 3; }},
      {"distance_threshold_m", [](CylinderDetectionOptions& o) { o.distance_threshold_m = 2; }},
      {"normal_threshold_deg", [](CylinderDetectionOptions& o) { o.normal_threshold_deg = 0; }},
      {"normal_threshold_deg", [](CylinderDetectionOptions& o) { o.normal_threshold_deg = 95; }},
      {"connectivity_m", [](CylinderDetectionOptions& o) { o.connectivity_m = -0.1; }},
      {"miss_probability", [](CylinderDetectionOptions& o) { o.miss_probability = 0; }},
      {"min_length_m", [](CylinderDetectionOptions& o) { o.min_length_m = INFINITY; }},
      {"min_arc_deg", [](CylinderDetectionOptions& o) { o.min_arc_deg = 400; }},
      {"max_bend_deg", [](CylinderDetectionOptions& o) { o.max_bend_deg = 0; }},
      {"gap_threshold_m", [](CylinderDetectionOptions& o) { o.gap_threshold_m = 0; }},
      {"max_cylinders", [](CylinderDetectionOptions& o) { o.max_cylinders = 0; }},
      {"max_candidates", [](CylinderDetectionOptions& o) { o.max_candidates = 10; }},
  };
  for (const auto& c : cases) {
    CylinderDetectionOptions o;
    c.set(o);
    r = DetectCylinders(s.cloud, *s.tree, s.scale, {}, o);
    ASSERT_FALSE(r.ok()) << c.field;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument) << c.field;
    EXPECT_NE(r.error().message.find(c.field), std::string::npos) << r.error().message;
  }
}

TEST(CylinderDetection, CancellationStopsWithKCancelled) {
  const Scene& s = PipesWallFloorElbow();
  int calls = 0;
  Progress cancel([&](std::string_view, double) { return ++calls < 3; }, std::chrono::milliseconds(0));
  auto r = DetectCylinders(s.cloud, *s.tree, s.scale, {}, {}, cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

TEST(CylinderDetection, MaxCylindersStopsEarly) {
  const Scene& s = PipesWallFloorElbow();
  CylinderDetectionOptions o;
  o.max_cylinders = 1;
  auto r = DetectCylinders(s.cloud, *s.tree, s.scale, {}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size(), 1u);
}

}  // namespace
}  // namespace asbuilt
