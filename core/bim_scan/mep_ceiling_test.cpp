// ExtractMepComponents on the generated MEP ceiling (core/synth's
// BuildMepCeilingScene): a floor with columns, core, beams and slabs, pipe
// and duct runs with elbows, tees and reducers, hangers and floor clutter,
// as built with deviations, scanned from several stations. 300 k points
// keep the test short, so the floor is a small one (10 m x 6 m, 30
// components, 3 stations: ~20 mm median spacing of the MEP points, twice as
// sparse as the job's 10 mm voxel grid).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/bim_scan/class_metrics.h"
#include "core/bim_scan/mep_extraction.h"
#include "core/synth/mep_ceiling_scene.h"

namespace asbuilt::bim_scan {
namespace {

using Eigen::Vector3d;

struct Ceiling {
  synth::MepCeilingScene scene;
  PointCloud scan;  // in the design's frame
  bim::AsBuiltModel model;
};

const Ceiling& Floor() {
  static const Ceiling c = [] {
    Ceiling out;
    synth::MepCeilingOptions o;
    o.width_m = 10.0;
    o.depth_m = 6.0;
    o.components = 30;
    o.stations = 3;
    o.target_points = 300000;
    auto scene = synth::BuildMepCeilingScene(o, 5);
    EXPECT_TRUE(scene.ok()) << scene.error().ToString();
    if (!scene.ok()) return out;
    out.scene = std::move(scene).value();
    // The truth registration: scan points into the design frame, kept to
    // the millimetre around the design's georeferenced origin.
    out.scan = PointCloud(o.origin);
    out.scan.Reserve(out.scene.scan.size());
    for (size_t i = 0; i < out.scene.scan.size(); ++i) {
      out.scan.AddGlobal(out.scene.scan_to_design * out.scene.scan.GlobalPosition(i));
    }
    auto model = ExtractMepComponents(out.scan, out.scene.design);
    EXPECT_TRUE(model.ok()) << model.error().ToString();
    if (model.ok()) out.model = std::move(model).value();
    return out;
  }();
  return c;
}

TEST(MepCeiling, ClassesAgainstTheGeneratedTruth) {
  const Ceiling& c = Floor();
  ASSERT_EQ(c.model.point_class.size(), c.scene.point_class.size());
  auto m = ScoreClasses(c.model.point_class, c.scene.point_class);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  for (const ClassScore& s : m->classes) {
    const std::string name(bim::ScanClassName(s.scan_class));
    ::testing::Test::RecordProperty(name + "_iou", std::to_string(s.iou));
    ::testing::Test::RecordProperty(name + "_precision", std::to_string(s.precision));
    ::testing::Test::RecordProperty(name + "_recall", std::to_string(s.recall));
  }
  ::testing::Test::RecordProperty("miou", std::to_string(m->mean_iou));
  // Measured (seed 5, generator of 2026-12-12 13:30): mIoU 0.72; other
  // 0.84, pipe 0.80, duct 0.94, elbow 0.88, tee 0.22, reducer 0.63,
  // structure 1.00. Below the 0.85 (docs/bim-scan.md, limits):
  // pipes seen by few points are not all found and their fittings go with
  // them; duct tees whose branch is not found stay duct; the fitting
  // classes hold 100-1300 points each, so one missed leg moves their IoU by
  // tens of percent.
  EXPECT_GE(m->mean_iou, 0.6);
  EXPECT_GE(m->Of(bim::ScanClass::kPipe).iou, 0.7);
  EXPECT_GE(m->Of(bim::ScanClass::kDuct).iou, 0.85);
  EXPECT_GE(m->Of(bim::ScanClass::kStructure).iou, 0.99);
  EXPECT_GE(m->Of(bim::ScanClass::kOther).iou, 0.75);
  EXPECT_GE(m->Of(bim::ScanClass::kElbow).recall, 0.7);
  EXPECT_GE(m->Of(bim::ScanClass::kTee).precision, 0.9);
  EXPECT_GE(m->Of(bim::ScanClass::kReducer).precision, 0.7);
}

// Whether an extracted segment lies along the truth segment: parallel, both
// its ends within `tol` of the truth's axis line, overlapping its extent.
bool Along(const bim::AsBuiltSegment& s, const synth::MepTruthComponent& t, double tol) {
  const Vector3d a = t.as_built_start, d = (t.as_built_end - t.as_built_start).normalized();
  const double length = (t.as_built_end - t.as_built_start).norm();
  const auto off = [&](const Vector3d& p) { return ((p - a) - (p - a).dot(d) * d).norm(); };
  if (off(s.start) > tol || off(s.end) > tol) return false;
  const double u0 = (s.start - a).dot(d), u1 = (s.end - a).dot(d);
  return std::min(std::max(u0, u1), length) - std::max(std::min(u0, u1), 0.0) > 0.1;
}

TEST(MepCeiling, InstalledSegmentsSeenByEnoughPointsAreFoundWithTheirSize) {
  const Ceiling& c = Floor();
  int checked = 0, found = 0, sized = 0;
  for (const synth::MepTruthComponent& t : c.scene.truth) {
    if (t.fitting != bim::FittingKind::kNone || t.object_id < 0) continue;
    const auto points = std::count(c.scene.scan.object_ids().begin(), c.scene.scan.object_ids().end(), t.object_id);
    if (points < 300) continue;  // the detection's reach at this density (see above)
    ++checked;
    const bim::AsBuiltSegment* match = nullptr;
    for (const bim::AsBuiltSegment& s : c.model.segments) {
      if (s.kind == t.kind && Along(s, t, 0.05)) match = &s;
    }
    if (!match) continue;
    ++found;
    if (t.section.shape == bim::SectionShape::kRound) {
      sized += std::abs(match->section.radius - t.section.radius) <= 0.002 ? 1 : 0;
    } else {  // one side seen at ~20 mm spacing: the far edge is known to ~2 cm
      sized += std::abs(match->section.width - t.section.width) <= 0.02 &&
                       std::abs(match->section.height - t.section.height) <= 0.02
                   ? 1
                   : 0;
    }
  }
  ::testing::Test::RecordProperty("segments_checked", checked);
  ::testing::Test::RecordProperty("segments_found", found);
  ::testing::Test::RecordProperty("segments_sized", sized);
  // Measured: 10 checked, 9 found along their axis within 5 cm, 8 of them
  // with their size (pipes 2 mm, ducts 2 cm).
  EXPECT_GE(checked, 10);
  EXPECT_GE(found, checked * 3 / 4);
  EXPECT_GE(sized, found * 3 / 4);
}

}  // namespace
}  // namespace asbuilt::bim_scan
