#include "core/bim_scan/mep_extraction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/bim_scan/class_metrics.h"
#include "core/bim_scan/mep_test_scene.h"

namespace asbuilt::bim_scan {
namespace {

using Eigen::Vector3d;
using testing::MepTestScan;
using testing::TruthFitting;
using testing::TruthSegment;

const MepTestScan& Scan() {
  static const MepTestScan scan = [] {
    auto s = testing::BuildMepTestScan();
    EXPECT_TRUE(s.ok()) << s.error().ToString();
    return s.ok() ? std::move(s).value() : MepTestScan{};
  }();
  return scan;
}

struct Extraction {
  bim::AsBuiltModel model;
  MepExtractionReport report;
};

const Extraction& Extracted() {
  static const Extraction e = [] {
    Extraction out;
    auto m = ExtractMepComponents(Scan().scan, Scan().design, {}, {}, &out.report);
    EXPECT_TRUE(m.ok()) << m.error().ToString();
    if (m.ok()) out.model = std::move(m).value();
    return out;
  }();
  return e;
}

double DistanceToLine(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = (b - a).normalized();
  const Vector3d v = p - a;
  return (v - v.dot(d) * d).norm();
}

// The extracted segment of the truth's kind, along it, nearest to the
// truth's mid point (as a segment, not its infinite line), or -1.
int MatchSegment(const bim::AsBuiltModel& model, const TruthSegment& t, double max_axis_m) {
  int best = -1;
  double best_d = max_axis_m;
  const Vector3d mid = 0.5 * (t.start + t.end), dir = (t.end - t.start).normalized();
  for (size_t k = 0; k < model.segments.size(); ++k) {
    const bim::AsBuiltSegment& s = model.segments[k];
    const Vector3d axis = s.end - s.start;
    if (s.kind != t.kind || std::abs(axis.normalized().dot(dir)) < 0.99) continue;
    const double u = std::clamp((mid - s.start).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
    const double d = (mid - (s.start + u * axis)).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(k);
    }
  }
  return best;
}

// Distance of the extracted end points from the truth's, either way round.
double EndError(const bim::AsBuiltSegment& s, const TruthSegment& t) {
  const double same = std::max((s.start - t.start).norm(), (s.end - t.end).norm());
  const double swapped = std::max((s.start - t.end).norm(), (s.end - t.start).norm());
  return std::min(same, swapped);
}

TEST(MepExtraction, ClassesOfTheTestCeilingAgreeWithTheTruth) {
  const Extraction& e = Extracted();
  ASSERT_EQ(e.model.point_class.size(), Scan().scan.size());
  ASSERT_EQ(e.model.instance.size(), Scan().scan.size());
  auto m = ScoreClasses(e.model.point_class, Scan().truth);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  for (const ClassScore& c : m->classes) {
    const std::string name(bim::ScanClassName(c.scan_class));
    ::testing::Test::RecordProperty(name + "_iou", std::to_string(c.iou));
    ::testing::Test::RecordProperty(name + "_precision", std::to_string(c.precision));
    ::testing::Test::RecordProperty(name + "_recall", std::to_string(c.recall));
  }
  ::testing::Test::RecordProperty("miou", std::to_string(m->mean_iou));
  // Measured 0.942 (other 0.92, pipe 0.99, duct 0.998, elbow 0.89, tee 0.93, reducer 0.92).
  EXPECT_GE(m->mean_iou, 0.85);
  EXPECT_EQ(m->mean_iou_classes, 6);
  EXPECT_GE(m->Of(bim::ScanClass::kPipe).iou, 0.95);
  EXPECT_GE(m->Of(bim::ScanClass::kDuct).iou, 0.95);
  EXPECT_GE(m->Of(bim::ScanClass::kElbow).iou, 0.8);
  EXPECT_GE(m->Of(bim::ScanClass::kTee).iou, 0.85);
  EXPECT_GE(m->Of(bim::ScanClass::kReducer).iou, 0.85);
  EXPECT_GE(m->Of(bim::ScanClass::kOther).iou, 0.8);
  EXPECT_GE(m->Of(bim::ScanClass::kStructure).iou, 0.995);
}

TEST(MepExtraction, EveryTruthSegmentIsFoundWithItsSizeAndEnds) {
  const Extraction& e = Extracted();
  EXPECT_EQ(e.model.segments.size(), Scan().segments.size());  // nothing spurious: hangers are not pipes
  for (size_t k = 0; k < Scan().segments.size(); ++k) {
    const TruthSegment& t = Scan().segments[k];
    SCOPED_TRACE("truth segment " + std::to_string(k));
    const int m = MatchSegment(e.model, t, 0.02);
    ASSERT_GE(m, 0);
    const bim::AsBuiltSegment& s = e.model.segments[static_cast<size_t>(m)];
    EXPECT_LE(DistanceToLine(s.start, t.start, t.end), 0.01);
    EXPECT_LE(DistanceToLine(s.end, t.start, t.end), 0.01);
    EXPECT_LE(EndError(s, t), 0.02);  // every end of this scene is seen
    if (t.kind == bim::DesignKind::kPipeSegment) {
      EXPECT_EQ(s.section.shape, bim::SectionShape::kRound);
      EXPECT_NEAR(s.section.radius, t.radius, 0.002);
    } else {
      EXPECT_EQ(s.section.shape, bim::SectionShape::kRectangular);
      EXPECT_NEAR(s.section.width, t.width, 0.005);
      EXPECT_NEAR(s.section.height, t.height, 0.005);
      EXPECT_GT(std::abs(s.width_axis.dot((t.end - t.start).normalized().cross(Vector3d::UnitZ()))), 0.99);
    }
    EXPECT_GT(s.confidence, 0.3);
    EXPECT_GT(s.inliers, 500);
    EXPECT_GE(s.instance, 0);
  }
}

TEST(MepExtraction, FittingsHaveTheirKindCentreAndJoinedSegments) {
  const Extraction& e = Extracted();
  EXPECT_EQ(e.model.fittings.size(), Scan().fittings.size());
  for (size_t k = 0; k < Scan().fittings.size(); ++k) {
    const TruthFitting& t = Scan().fittings[k];
    SCOPED_TRACE("truth fitting " + std::to_string(k));
    const bim::AsBuiltFitting* found = nullptr;
    for (const bim::AsBuiltFitting& f : e.model.fittings) {
      if (f.kind == t.kind && (f.centre - t.centre).norm() < 0.05) found = &f;
    }
    ASSERT_NE(found, nullptr);
    std::vector<int> expected;
    for (const int s : t.segments) expected.push_back(MatchSegment(e.model, Scan().segments[static_cast<size_t>(s)], 0.02));
    std::vector<int> got = found->segments;
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected);
    EXPECT_GT(found->points, 100);
    EXPECT_GT(found->confidence, 0.5);
  }
}

TEST(MepExtraction, ReportsWhatItMeasured) {
  const MepExtractionReport& r = Extracted().report;
  EXPECT_GT(r.structure_points, Scan().scan.size() / 2);
  EXPECT_GT(r.spacing_m, 0.002);
  EXPECT_LT(r.spacing_m, 0.03);
  EXPECT_GE(r.sparse_spacing_m, r.spacing_m);
  EXPECT_NEAR(r.noise_m, 0.0015, 0.001);  // 2 mm range noise, mostly across the surfaces
  EXPECT_GE(r.eps_m, 0.025);
  EXPECT_EQ(r.min_points, 20u);
  EXPECT_GE(r.instances, 2u);
}

// The design's MEP components 12 cm off where they were built: the
// extraction follows the points, the design only lends sizes.
TEST(MepExtraction, ComponentsComeFromThePointsNotTheDesign) {
  auto shifted = testing::BuildMepTestScan(0.2, Vector3d(0.12, -0.09, 0.05));
  ASSERT_TRUE(shifted.ok()) << shifted.error().ToString();
  auto m = ExtractMepComponents(shifted->scan, shifted->design);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  for (const TruthSegment& t : shifted->segments) {
    const int k = MatchSegment(*m, t, 0.02);
    ASSERT_GE(k, 0);
    EXPECT_LE(EndError(m->segments[static_cast<size_t>(k)], t), 0.02);
  }
  auto classes = ScoreClasses(m->point_class, shifted->truth);
  ASSERT_TRUE(classes.ok());
  EXPECT_GE(classes->mean_iou, 0.85);
}

// Without a design: no sizes, no fitting dimensions, no structure; the
// catalog and the geometry stand in (B16.9 tee and elbow, a duct corner at
// the other leg's side), the floor, slab and wall are large planes. The beam
// (a box under the slab) then passes for a duct: structure the design does
// not list is only recognised when it is a large plane.
TEST(MepExtraction, WorksWithoutADesign) {
  auto m = ExtractMepComponents(Scan().scan, bim::DesignModel{});
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  for (const TruthSegment& t : Scan().segments) EXPECT_GE(MatchSegment(*m, t, 0.02), 0);
  for (const TruthFitting& t : Scan().fittings) {
    bool found = false;
    for (const bim::AsBuiltFitting& f : m->fittings) found = found || (f.kind == t.kind && (f.centre - t.centre).norm() < 0.05);
    EXPECT_TRUE(found) << "fitting at " << (t.centre - testing::kTestOrigin).transpose();
  }
  auto classes = ScoreClasses(m->point_class, Scan().truth);
  ASSERT_TRUE(classes.ok());
  // Measured 0.898: without the design's radius range a few leftover
  // strips (beam and duct edges) pass for small pipes.
  EXPECT_GE(classes->Of(bim::ScanClass::kPipe).iou, 0.85);
  EXPECT_GE(classes->Of(bim::ScanClass::kDuct).recall, 0.95);
  EXPECT_GE(classes->Of(bim::ScanClass::kStructure).precision, 0.99);
  EXPECT_GE(classes->Of(bim::ScanClass::kStructure).recall, 0.4);
}

// A coarser scan (0.3 deg, ~2.2x fewer points, 12 mm median and 18 mm
// 90th-percentile spacing, as after the job's 10 mm voxel grid): eps grows
// with the spacing instead of shattering the runs into noise.
TEST(MepExtraction, SparseScanRaisesEpsAndStillFindsTheRuns) {
  auto sparse = testing::BuildMepTestScan(0.3);
  ASSERT_TRUE(sparse.ok()) << sparse.error().ToString();
  MepExtractionReport rep;
  auto m = ExtractMepComponents(sparse->scan, sparse->design, {}, {}, &rep);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_GT(rep.eps_m, 0.03);
  for (const TruthSegment& t : sparse->segments) EXPECT_GE(MatchSegment(*m, t, 0.02), 0);
  EXPECT_EQ(m->fittings.size(), sparse->fittings.size());
  auto classes = ScoreClasses(m->point_class, sparse->truth);
  ASSERT_TRUE(classes.ok());
  EXPECT_GE(classes->mean_iou, 0.85);  // measured 0.94
}

TEST(MepExtraction, DegenerateInputsGiveTypedErrors) {
  const bim::DesignModel& design = Scan().design;
  EXPECT_EQ(ExtractMepComponents(PointCloud(testing::kTestOrigin), design).error().code, ErrorCode::kInvalidData);

  PointCloud nan(testing::kTestOrigin);
  nan.positions().assign(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(ExtractMepComponents(nan, design).error().code, ErrorCode::kInvalidData);

  // Only the floor slab's top: all structure.
  PointCloud floor(testing::kTestOrigin);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) floor.positions().emplace_back(1.0f + 0.02f * i, 1.0f + 0.02f * j, 0.0f);
  }
  auto only_structure = ExtractMepComponents(floor, design);
  ASSERT_FALSE(only_structure.ok());
  EXPECT_EQ(only_structure.error().code, ErrorCode::kDegenerate);

  // Scattered points in mid air: no instance.
  PointCloud dust(testing::kTestOrigin);
  for (int i = 0; i < 200; ++i) dust.positions().emplace_back(1.0f + 0.037f * i, 2.0f + 0.011f * (i % 7), 1.5f);
  auto no_instance = ExtractMepComponents(dust, design);
  ASSERT_FALSE(no_instance.ok());
  EXPECT_EQ(no_instance.error().code, ErrorCode::kDegenerate);

  MepExtractionOptions bad;
  bad.eps_m = -1.0;
  EXPECT_EQ(ExtractMepComponents(floor, design, bad).error().code, ErrorCode::kInvalidArgument);
  bad = {};
  bad.min_points = 20000;
  EXPECT_EQ(ExtractMepComponents(floor, design, bad).error().code, ErrorCode::kInvalidArgument);
  bad = {};
  bad.threads = -2;
  EXPECT_EQ(ExtractMepComponents(floor, design, bad).error().code, ErrorCode::kInvalidArgument);
}

TEST(MepExtraction, NonFinitePointsAreOtherAndKeepTheOrder) {
  PointCloud scan = Scan().scan;
  scan.positions()[0] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  MepExtractionReport rep;
  auto m = ExtractMepComponents(scan, Scan().design, {}, {}, &rep);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(rep.non_finite_points, 1u);
  EXPECT_EQ(m->point_class[0], bim::ScanClass::kOther);
  EXPECT_EQ(m->instance[0], -1);
  EXPECT_EQ(m->point_class.size(), scan.size());
}

TEST(MepExtraction, CancellationStopsWithKCancelled) {
  for (const char* at : {"structure", "components", "labels"}) {
    SCOPED_TRACE(at);
    const std::string stage = at;
    Progress cancel([stage](std::string_view s, double) { return s != stage; }, std::chrono::milliseconds(0));
    auto m = ExtractMepComponents(Scan().scan, Scan().design, {}, cancel);
    ASSERT_FALSE(m.ok());
    EXPECT_EQ(m.error().code, ErrorCode::kCancelled);
  }
}

}  // namespace
}  // namespace asbuilt::bim_scan
