#include "core/fitting/pipe_ends.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "core/catalog/pipe_catalog.h"
#include "core/fitting/cylinder_refine.h"
#include "core/geometry/normal_estimation.h"
#include "core/synth/ground_truth.h"
#include "core/synth/material.h"
#include "core/synth/pipe_router.h"
#include "core/synth/prism_object.h"
#include "core/synth/scan_result.h"
#include "core/synth/sections.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;

const catalog::PipeSize& Size(const char* nominal) {
  return *catalog::DefaultPipeCatalog().FindNominal(nominal, "ASME B36.10M");
}

// A scanned pipe line along +x at 3 m height: `build` lays it out from
// x = 0 with a router; one station 4 m in front, 2 mm range noise, PCA normals.
struct ScannedLine {
  PointCloud cloud;
  std::unique_ptr<KdTree> tree;
  CloudScale scale;
  synth::SceneTruth truth;
};

template <typename Build>
ScannedLine Scan(Build&& build, uint64_t seed = 7) {
  ScannedLine out;
  synth::Scene scene("line", seed, Vector3d(500000.0, 4000000.0, 100.0));
  build(scene);
  scene.Finalize();
  synth::TlsOptions tls;
  tls.stations = {Vector3d(2.0, -4.0, 1.6)};
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.08;
  tls.horizontal_min_deg = 20.0;
  tls.horizontal_max_deg = 160.0;
  tls.vertical_min_deg = 0.0;
  tls.vertical_max_deg = 45.0;
  tls.range_noise_sigma_m = 0.002;
  tls.outlier_fraction = 0.05;
  auto scan = synth::ScanTls(scene, tls, seed);
  EXPECT_TRUE(scan.ok()) << scan.error().ToString();
  out.truth = synth::TruthFor(scene, *scan);
  out.cloud = std::move(scan->cloud);
  out.tree = std::make_unique<KdTree>(out.cloud.positions());
  out.scale = EstimateCloudScale(out.cloud, *out.tree).value();
  EXPECT_TRUE(EstimateNormals(out.cloud, *out.tree).ok());
  return out;
}

synth::PipeRouter Router(synth::Scene& scene, const char* nominal) {
  return synth::PipeRouter(scene, "L-1", Size(nominal), Vector3d(0.0, 0.0, 3.0), Vector3d::UnitX(),
                           synth::StandardMaterial("steel"));
}

// The truth pipe's points, and its cylinder refined on them, as the job's
// growth would give it (the fit is not what is tested here).
struct Fitted {
  Cylinder cylinder;
  std::vector<uint32_t> inliers;
};

Fitted FitAll(const ScannedLine& line, double radius) {
  Fitted f;
  const Cylinder guess{Vector3d(0.0, 0.0, 3.0), Vector3d::UnitX(), radius};
  std::vector<uint32_t> near;
  for (uint32_t i = 0; i < line.cloud.size(); ++i) {
    const Vector3d p = line.cloud.positions()[i].cast<double>();
    if (std::abs(SignedSurfaceDistance(guess, p)) < 0.006) near.push_back(i);
  }
  auto fit = RefineCylinder(line.cloud, near, guess);
  EXPECT_TRUE(fit.ok()) << fit.error().ToString();
  f.cylinder = fit->cylinder;
  f.inliers = fit->inliers;
  return f;
}

double EndError(const PipeEnds& ends, const Cylinder& axis, double true_end_x) {
  const double fitted = AxisParameter(axis, AxisPoint(ends.segments.back().segment.cylinder, ends.segments.back().segment.end));
  return fitted - AxisParameter(axis, Vector3d(true_end_x, 0.0, 3.0));
}

TEST(PipeEnds, AFlangeJointCutsTheExtentAndKeepsThePickedPipe) {
  double joint_x = 0.0;
  ScannedLine line = Scan([&](synth::Scene& scene) {
    auto r = Router(scene, "NPS 4");
    ASSERT_TRUE(r.Straight(2.0).ok());
    joint_x = r.position().x();
    ASSERT_TRUE(r.FlangePair().ok());
    ASSERT_TRUE(r.Straight(1.5).ok());
  });
  const Fitted fit = FitAll(line, 0.5 * Size("NPS 4").outside_diameter_m);
  const Vector3d pick(1.0, -0.057, 3.0);
  auto trimmed = TrimCylinder(line.cloud, fit.inliers, fit.cylinder);
  ASSERT_TRUE(trimmed.ok());
  ASSERT_EQ(trimmed->size(), 1u) << "without the joint check one segment spans both pipes";
  auto ends = TrimPipeEnds(line.cloud, *line.tree, line.scale, fit.inliers, fit.cylinder, std::span(&pick, 1));
  ASSERT_TRUE(ends.ok()) << ends.error().ToString();
  EXPECT_EQ(ends->joints_cut, 1);
  ASSERT_EQ(ends->segments.size(), 1u);
  EXPECT_EQ(ends->end_kinds[0][1], PipeEndKind::kJoint);
  // The pipe ends where the weld-neck hub starts (the router's position before the pair).
  EXPECT_LE(std::abs(EndError(*ends, fit.cylinder, joint_x)), 0.010) << EndError(*ends, fit.cylinder, joint_x);
}

TEST(PipeEnds, AnElbowEndMovesBackToTheTangentPoint) {
  double tangent_x = 0.0;
  ScannedLine line = Scan([&](synth::Scene& scene) {
    auto r = Router(scene, "NPS 6");
    ASSERT_TRUE(r.Straight(3.0).ok());
    tangent_x = r.position().x();
    ASSERT_TRUE(r.Bend(Vector3d(0.0, 0.0, -1.0), 0.5 * std::numbers::pi).ok());
    ASSERT_TRUE(r.Straight(1.0).ok());
  });
  const Fitted fit = FitAll(line, 0.5 * Size("NPS 6").outside_diameter_m);
  const Vector3d pick(1.5, -0.08, 3.0);
  auto trimmed = TrimCylinder(line.cloud, fit.inliers, fit.cylinder);
  ASSERT_TRUE(trimmed.ok());
  ASSERT_FALSE(trimmed->empty());
  const double before = AxisParameter(fit.cylinder, AxisPoint(trimmed->back().segment.cylinder, trimmed->back().segment.end)) -
                        AxisParameter(fit.cylinder, Vector3d(tangent_x, 0.0, 3.0));
  auto ends = TrimPipeEnds(line.cloud, *line.tree, line.scale, fit.inliers, fit.cylinder, std::span(&pick, 1));
  ASSERT_TRUE(ends.ok()) << ends.error().ToString();
  ASSERT_EQ(ends->segments.size(), 1u);
  const double after = EndError(*ends, fit.cylinder, tangent_x);
  RecordProperty("elbow_end_mm_before", std::to_string(before * 1e3));
  RecordProperty("elbow_end_mm_after", std::to_string(after * 1e3));
  EXPECT_EQ(ends->end_kinds[0][1], PipeEndKind::kDeparture);
  EXPECT_LE(std::abs(after), 0.010) << "trimming alone ended " << before * 1e3 << " mm off";
}

TEST(PipeEnds, AReducerEndMovesBackToWhereTheConeStarts) {
  double cone_x = 0.0;
  ScannedLine line = Scan([&](synth::Scene& scene) {
    auto r = Router(scene, "NPS 8");
    ASSERT_TRUE(r.Straight(2.5).ok());
    cone_x = r.position().x();
    ASSERT_TRUE(r.Reduce(Size("NPS 6")).ok());
    ASSERT_TRUE(r.Straight(1.0).ok());
  });
  const Fitted fit = FitAll(line, 0.5 * Size("NPS 8").outside_diameter_m);
  const Vector3d pick(1.0, -0.1, 3.0);
  auto ends = TrimPipeEnds(line.cloud, *line.tree, line.scale, fit.inliers, fit.cylinder, std::span(&pick, 1));
  ASSERT_TRUE(ends.ok()) << ends.error().ToString();
  ASSERT_FALSE(ends->segments.empty());
  EXPECT_LE(std::abs(EndError(*ends, fit.cylinder, cone_x)), 0.010);
}

TEST(PipeEnds, ATeeEndsThePipeAtItsRunNotAtTheNextPipe) {
  double tee_x = 0.0;
  ScannedLine line = Scan([&](synth::Scene& scene) {
    auto r = Router(scene, "NPS 4");
    ASSERT_TRUE(r.Straight(2.0).ok());
    tee_x = r.position().x();
    auto branch = r.Tee(Vector3d::UnitZ());  // a riser
    ASSERT_TRUE(branch.ok());
    ASSERT_TRUE(branch->Straight(0.8).ok());
    ASSERT_TRUE(r.Straight(1.5).ok());
  });
  const Fitted fit = FitAll(line, 0.5 * Size("NPS 4").outside_diameter_m);
  const Vector3d pick(1.0, -0.057, 3.0);
  auto ends = TrimPipeEnds(line.cloud, *line.tree, line.scale, fit.inliers, fit.cylinder, std::span(&pick, 1));
  ASSERT_TRUE(ends.ok()) << ends.error().ToString();
  EXPECT_EQ(ends->tees_cut, 1);
  ASSERT_EQ(ends->segments.size(), 1u);
  EXPECT_EQ(ends->end_kinds[0][1], PipeEndKind::kTee);
  // B16.9 C of NPS 4 is 105 mm, the generator's 102.3 mm.
  EXPECT_LE(std::abs(EndError(*ends, fit.cylinder, tee_x)), 0.010) << EndError(*ends, fit.cylinder, tee_x);
}

TEST(PipeEnds, AnOpenEndStaysWhereTheInliersEnd) {
  ScannedLine line = Scan([&](synth::Scene& scene) {
    auto r = Router(scene, "NPS 4");
    ASSERT_TRUE(r.Straight(3.0).ok());
  });
  const Fitted fit = FitAll(line, 0.5 * Size("NPS 4").outside_diameter_m);
  const Vector3d pick(1.0, -0.057, 3.0);
  auto ends = TrimPipeEnds(line.cloud, *line.tree, line.scale, fit.inliers, fit.cylinder, std::span(&pick, 1));
  ASSERT_TRUE(ends.ok()) << ends.error().ToString();
  ASSERT_EQ(ends->segments.size(), 1u);
  EXPECT_EQ(ends->joints_cut, 0);
  EXPECT_EQ(ends->tees_cut, 0);
  EXPECT_EQ(ends->ends_moved, 0);
  EXPECT_LE(std::abs(EndError(*ends, fit.cylinder, 3.0)), 0.010);
  const double start = AxisParameter(fit.cylinder, AxisPoint(ends->segments[0].segment.cylinder, ends->segments[0].segment.start)) -
                       AxisParameter(fit.cylinder, Vector3d(0.0, 0.0, 3.0));
  EXPECT_LE(std::abs(start), 0.010);
}

TEST(PipeEnds, ABeamUnderThePipeDoesNotCutIt) {
  ScannedLine line = Scan([&](synth::Scene& scene) {
    auto r = Router(scene, "NPS 4");
    ASSERT_TRUE(r.Straight(3.0).ok());
    // An I-beam across the pipe, its top flange touching the pipe's bottom.
    const double top = 3.0 - 0.5 * Size("NPS 4").outside_diameter_m;
    synth::PrismPlacement beam{synth::ISection(0.2, 0.1, 0.008, 0.012), Vector3d(1.5, -1.0, top - 0.1),
                               Vector3d::UnitY(), Vector3d::UnitX(), 2.0};
    ASSERT_TRUE(synth::AddPrismObject(scene, synth::ObjectType::kBeam, "beam", synth::StandardMaterial("steel"), beam).ok());
  });
  const Fitted fit = FitAll(line, 0.5 * Size("NPS 4").outside_diameter_m);
  const Vector3d pick(0.5, -0.057, 3.0);
  auto ends = TrimPipeEnds(line.cloud, *line.tree, line.scale, fit.inliers, fit.cylinder, std::span(&pick, 1));
  ASSERT_TRUE(ends.ok()) << ends.error().ToString();
  EXPECT_EQ(ends->joints_cut, 0);
  EXPECT_EQ(ends->tees_cut, 0);
  ASSERT_FALSE(ends->segments.empty());
  EXPECT_LE(std::abs(EndError(*ends, fit.cylinder, 3.0)), 0.010);
}

TEST(PipeEnds, BadInputIsAClearError) {
  ScannedLine line = Scan([&](synth::Scene& scene) {
    auto r = Router(scene, "NPS 4");
    ASSERT_TRUE(r.Straight(1.0).ok());
  });
  const Fitted fit = FitAll(line, 0.5 * Size("NPS 4").outside_diameter_m);
  const KdTree other(std::vector<Eigen::Vector3f>{Eigen::Vector3f::Zero()});
  EXPECT_EQ(TrimPipeEnds(line.cloud, other, line.scale, fit.inliers, fit.cylinder, {}).error().code,
            ErrorCode::kInvalidArgument);
  CloudScale nan = line.scale;
  nan.noise = NAN;
  EXPECT_EQ(TrimPipeEnds(line.cloud, *line.tree, nan, fit.inliers, fit.cylinder, {}).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(TrimPipeEnds(line.cloud, *line.tree, line.scale, {}, fit.cylinder, {}).error().code,
            ErrorCode::kInvalidData);
  PipeEndOptions bad;
  bad.ring_sector_fraction = 0.0;
  EXPECT_EQ(TrimPipeEnds(line.cloud, *line.tree, line.scale, fit.inliers, fit.cylinder, {}, {}, bad).error().code,
            ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt
