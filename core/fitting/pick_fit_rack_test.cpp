// FitPick on scanned pipe racks against the synth truth: the clicks a user
// makes on each straight pipe (NPS 1/2..24, the side facing the scanner),
// on a cloud prepared as the fit_pipes job prepares it (PCA normals).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/catalog/pipe_catalog.h"
#include "core/fitting/catalog_snap.h"
#include "core/fitting/pick_fit.h"
#include "core/fitting/rack_test_scene.h"

namespace asbuilt {
namespace {

using fitting_testing::ScannedRack;
using fitting_testing::ScannedRackScene;

struct PickErrors {
  std::vector<double> radius_mm, axis_deg, offset_mm;
  int clicks = 0, confident = 0, nominal_right = 0;
  std::map<std::string, int> reasons;
};

using fitting_testing::Max;
using fitting_testing::Median;

bool InRange(const synth::CylinderTruth& c) {
  const auto* size = catalog::DefaultPipeCatalog().FindNominal(c.nominal, c.standard);
  return size != nullptr && size->nominal_size_m >= 0.5 * 0.0254 - 1e-9 && size->nominal_size_m <= 24 * 0.0254 + 1e-9;
}

void ClickRack(uint64_t seed, PickErrors& e) {
  const ScannedRackScene& rack = ScannedRack(seed);
  ASSERT_FALSE(rack.cloud.empty());
  for (const auto& object : rack.truth.objects) {
    if (object.type != synth::ObjectType::kPipe || !object.cylinder || !InRange(*object.cylinder)) continue;
    const Cylinder truth = rack.Local(*object.cylinder);
    for (const double f : {0.3, 0.5, 0.7}) {
      const auto click = rack.ClickOn(object, f);
      if (!click) continue;
      ++e.clicks;
      auto fit = FitPick(rack.cloud, *rack.tree, rack.scale, *click);
      ASSERT_TRUE(fit.ok()) << fit.error().ToString();
      if (!fit->verdict.confident) {
        ++e.reasons[fit->verdict.reason.substr(0, fit->verdict.reason.find('('))];
        continue;
      }
      ++e.confident;
      e.radius_mm.push_back(std::abs(fit->cylinder.radius - truth.radius) * 1e3);
      e.axis_deg.push_back(AxisAngleDeg(fit->cylinder.direction, truth.direction));
      e.offset_mm.push_back(DistanceToAxis(truth, fit->cylinder.point) * 1e3);
      // A confident pick is on the pipe clicked, not a neighbour: its centre
      // within a radius (+1 cm) of the clicked pipe's axis (a neighbour's is
      // two radii and a gap away), its axis within 10 degrees. One section
      // seen over a short arc from below is only a start (radius and axis a
      // few mm and degrees off); FitMultiPickPipe refines it along the pipe.
      EXPECT_LT(e.axis_deg.back(), 10.0) << object.name << " at " << f;
      EXPECT_LT(e.offset_mm.back(), 1000 * truth.radius + 10.0) << object.name << " at " << f;
      auto snap = SnapToCatalog(fit->cylinder.radius);
      if (snap.ok() && snap->snapped() && snap->size->nominal == object.cylinder->nominal) ++e.nominal_right;
    }
  }
}

TEST(PickFitRack, ClicksOnScannedRackPipesAreConfidentAndMatchTheTruth) {
  PickErrors e;
  ClickRack(3, e);
  ClickRack(4, e);
  RecordProperty("clicks", e.clicks);
  RecordProperty("confident", e.confident);
  RecordProperty("nominal_right", e.nominal_right);
  RecordProperty("radius_mm_median", std::to_string(Median(e.radius_mm)));
  RecordProperty("radius_mm_max", std::to_string(Max(e.radius_mm)));
  RecordProperty("axis_deg_median", std::to_string(Median(e.axis_deg)));
  RecordProperty("axis_deg_max", std::to_string(Max(e.axis_deg)));
  std::string reasons;
  for (const auto& [why, n] : e.reasons) reasons += why + " x" + std::to_string(n) + "; ";
  RecordProperty("refusals", reasons);
  RecordProperty("offset_mm_median", std::to_string(Median(e.offset_mm)));
  // Measured (docs/algorithms-fitting.md): 76 of 97 clicks confident, the
  // rest refused with a reason (16 planar where only a sliver of a small
  // pipe is seen, 2 not cylindrical, 2 not a circle, 1 too few points);
  // one section's radius median 1.7 mm, axis median 0.75 deg.
  EXPECT_GE(e.confident, e.clicks * 75 / 100) << reasons;
  EXPECT_LE(Median(e.axis_deg), 1.0);
  EXPECT_LE(Median(e.radius_mm), 2.0);
}

// Clicks on the rack's elbows (mid-bend, the side facing the first station,
// and one flank) are refused or flagged, never confident pipes.
TEST(PickFitRack, ClicksOnScannedRackElbowsAreNotConfidentPipes) {
  int clicks = 0, confident = 0;
  std::string verdicts;
  for (const uint64_t seed : {3, 4}) {
    const ScannedRackScene& rack = ScannedRack(seed);
    ASSERT_FALSE(rack.cloud.empty());
    for (const auto& object : rack.truth.objects) {
      if (object.type != synth::ObjectType::kElbow || !object.elbow) continue;
      const synth::ElbowTruth& e = *object.elbow;
      const Eigen::Vector3d centre = e.centre - rack.cloud.origin();
      const Eigen::Vector3d v = e.plane_normal.cross(e.start_direction);
      const double a = 0.5 * e.angle_rad;
      const Eigen::Vector3d on_line = centre + e.bend_radius * (std::cos(a) * e.start_direction + std::sin(a) * v);
      for (const Eigen::Vector3d& side : {Eigen::Vector3d(rack.station - on_line), Eigen::Vector3d(e.plane_normal)}) {
        const Eigen::Vector3d target = on_line + e.tube_radius * side.normalized();
        std::optional<Eigen::Vector3d> click;
        double best = 1e300;
        for (uint32_t i = 0; i < rack.cloud.size(); ++i) {
          if (rack.cloud.object_ids()[i] != object.id) continue;
          const double d = (rack.cloud.positions()[i].cast<double>() - target).squaredNorm();
          if (d < best) best = d, click = rack.cloud.positions()[i].cast<double>();
        }
        if (!click || best > 0.02 * 0.02) continue;  // that side is not seen
        ++clicks;
        auto fit = FitPick(rack.cloud, *rack.tree, rack.scale, *click);
        ASSERT_TRUE(fit.ok()) << fit.error().ToString();
        verdicts += object.name + ": " + (fit->verdict.confident ? "pipe" : fit->verdict.reason) + "; ";
        if (fit->verdict.confident) ++confident;
      }
    }
  }
  RecordProperty("clicks", clicks);
  RecordProperty("verdicts", verdicts);
  EXPECT_GE(clicks, 4) << verdicts;
  EXPECT_EQ(confident, 0) << verdicts;
}

}  // namespace
}  // namespace asbuilt
