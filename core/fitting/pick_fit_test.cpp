#include "core/fitting/pick_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numbers>

#include "core/catalog/pipe_catalog.h"
#include "core/fitting/fitting_test_scenes.h"
#include "core/synth/pipe_router.h"
#include "core/synth/prism_object.h"
#include "core/synth/scan_result.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt {
namespace {

using namespace synth;
constexpr double kPi = std::numbers::pi;
const Eigen::Vector3d kStation(0, 0, 1.25);

// Vertical pipes NPS 1/2 .. 24 standing in a fan around one TLS station (so
// each is seen from one side only), a wall, a box duct and a 4" elbow,
// scanned with 2 mm range noise and 10 % ghost outliers.
struct TestSite {
  PointCloud cloud;
  SceneTruth truth;
  std::vector<int32_t> pipes;
  int32_t wall = -1, duct = -1, elbow = -1;
  std::unique_ptr<KdTree> tree;
  CloudScale scale;
};

Eigen::Vector3d Horizontal(double azimuth_deg) {
  const double a = azimuth_deg * kPi / 180;
  return {std::cos(a), std::sin(a), 0.0};
}

const TestSite& Site() {
  static const TestSite* site = [] {
    auto* s = new TestSite;
    Scene scene("fitting-site", 7, {500000.0, 4000000.0, 100.0});
    const auto& catalog = catalog::DefaultPipeCatalog();
    const char* sizes[] = {"NPS 1/2", "NPS 1", "NPS 2", "NPS 3", "NPS 4", "NPS 6",
                           "NPS 8", "NPS 10", "NPS 12", "NPS 16", "NPS 20", "NPS 24"};
    const Material steel = StandardMaterial("painted_steel");
    double azimuth = 5.0;
    for (const char* name : sizes) {
      const catalog::PipeSize* size = catalog.FindNominal(name, "ASME B36.10M");
      const double od = size->outside_diameter_m;
      const double range = 1.5 + 4.0 * od;
      PipeRouter router(scene, "L", *size, kStation + range * Horizontal(azimuth) - Eigen::Vector3d(0, 0, 0.75),
                        Eigen::Vector3d::UnitZ(), steel);
      s->pipes.push_back(*router.Straight(1.5));
      azimuth += std::max(8.0, 2.5 * od / range * 180 / kPi);
    }
    const Eigen::Vector3d w = kStation + 3.0 * Horizontal(200);
    PrismPlacement wall{{{-1.5, -0.1}, {1.5, -0.1}, {1.5, 0.1}, {-1.5, 0.1}}, {w.x(), w.y(), 0.0},
                        Eigen::Vector3d::UnitZ(), Horizontal(290), 3.0};
    s->wall = *AddPrismObject(scene, ObjectType::kWall, "wall", StandardMaterial("concrete"), wall);
    const Eigen::Vector3d d = kStation + 2.0 * Horizontal(250);
    PrismPlacement duct{{{-0.2, -0.15}, {0.2, -0.15}, {0.2, 0.15}, {-0.2, 0.15}}, {d.x(), d.y(), 0.3},
                        Eigen::Vector3d::UnitZ(), Horizontal(250 + 30), 1.8};
    s->duct = *AddPrismObject(scene, ObjectType::kClutter, "duct", StandardMaterial("galvanised_steel"), duct);
    // A 4" elbow turning from vertical towards the station's left.
    const Eigen::Vector3d e = kStation + 1.6 * Horizontal(300) - Eigen::Vector3d(0, 0, 0.6);
    PipeRouter bend(scene, "E", *catalog.FindNominal("NPS 4", "ASME B36.10M"), e, Eigen::Vector3d::UnitZ(), steel);
    (void)bend.Straight(0.2);
    s->elbow = *bend.Bend(Horizontal(30), kPi / 2);
    (void)bend.Straight(0.2);
    scene.Finalize();
    TlsOptions tls;
    tls.stations = {kStation};
    tls.horizontal_step_deg = tls.vertical_step_deg = 0.06;
    tls.horizontal_max_deg = 330;
    tls.vertical_min_deg = -35;
    tls.vertical_max_deg = 30;
    tls.range_noise_sigma_m = 0.002;
    tls.outlier_fraction = 0.1;
    auto scan = ScanTls(scene, tls, 11);
    if (!scan.ok()) std::abort();
    s->truth = TruthFor(scene, *scan);
    s->cloud = std::move(scan->cloud);
    s->tree = std::make_unique<KdTree>(s->cloud.positions());
    s->scale = *EstimateCloudScale(s->cloud, *s->tree);
    return s;
  }();
  return *site;
}

// The cloud point of `object` nearest to `target` (local): what a click selects.
Eigen::Vector3d ClickNear(const TestSite& s, int32_t object, const Eigen::Vector3d& target_local) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d pick = target_local;
  for (size_t i = 0; i < s.cloud.size(); ++i) {
    if (s.cloud.object_ids()[i] != object) continue;
    const double d = (s.cloud.positions()[i].cast<double>() - target_local).squaredNorm();
    if (d < best) best = d, pick = s.cloud.positions()[i].cast<double>();
  }
  return pick;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(PickFitTest, ScannedPipesNps1HalfTo24MatchTheTruth) {
  const TestSite& s = Site();
  const Eigen::Vector3d origin = s.cloud.origin();
  std::vector<double> radius_err, angle_err;
  for (const int32_t id : s.pipes) {
    const ObjectTruth& t = *s.truth.Object(id);
    const CylinderTruth& c = *t.cylinder;
    const Eigen::Vector3d mid = c.axis_point - origin + 0.5 * c.length * c.direction;
    Eigen::Vector3d toward = kStation - mid;
    toward -= toward.dot(c.direction) * c.direction;
    const Eigen::Vector3d pick = ClickNear(s, id, mid + c.radius * toward.normalized());
    auto fit = FitPick(s.cloud, *s.tree, s.scale, pick);
    ASSERT_TRUE(fit.ok()) << fit.error().ToString();
    // NPS 1/2 (r 10.7 mm, ~4 spacings across its visible half at this
    // density) is at the resolution limit: refusing it is acceptable,
    // returning a wrong confident pipe is not (checked below).
    const bool at_limit = c.nominal == "NPS 1/2";
    if (!at_limit) {
      EXPECT_TRUE(fit->verdict.confident) << c.nominal << ": " << fit->verdict.reason;
    }
    if (!fit->has_cylinder) {
      if (!at_limit) {
        ADD_FAILURE() << c.nominal << ": no cylinder";
      }
      std::printf("%-8s %s\n", c.nominal.c_str(), fit->verdict.reason.c_str());
      continue;
    }
    const double dr = std::abs(fit->cylinder.radius - c.radius);
    const double da = AxisAngleDeg(fit->cylinder.direction, c.direction);
    const Cylinder truth{c.axis_point - origin, c.direction, c.radius};
    radius_err.push_back(dr);
    angle_err.push_back(da);
    std::printf("%-8s r %.4f  dr %.2f mm  axis %.3f deg  offset %.2f mm  band %zu  rms %.2f mm  it %d/%d\n",
                c.nominal.c_str(), c.radius, dr * 1e3, da, DistanceToAxis(truth, fit->cylinder.point) * 1e3,
                fit->band.size(), fit->rms * 1e3, fit->axis_iterations, fit->circle_iterations);
    EXPECT_LT(dr, 0.002) << c.nominal;
    EXPECT_LT(DistanceToAxis(truth, fit->cylinder.point), 0.004) << c.nominal;
  }
  const double mr = Median(radius_err), ma = Median(angle_err);
  std::printf("median radius error %.3f mm, median axis error %.3f deg, max %.3f mm / %.3f deg\n", mr * 1e3, ma,
              *std::max_element(radius_err.begin(), radius_err.end()) * 1e3,
              *std::max_element(angle_err.begin(), angle_err.end()));
  EXPECT_LE(mr, 0.0005);
  EXPECT_LE(ma, 0.1);
}

TEST(PickFitTest, WallDuctElbowAndEmptySpaceAreNotConfidentPipes) {
  const TestSite& s = Site();
  const Eigen::Vector3d origin = s.cloud.origin();
  auto fit_at = [&](int32_t id, const Eigen::Vector3d& target) {
    auto f = FitPick(s.cloud, *s.tree, s.scale, ClickNear(s, id, target));
    EXPECT_TRUE(f.ok());
    return *f;
  };
  const PickFit wall = fit_at(s.wall, kStation + 2.9 * Horizontal(200));
  EXPECT_EQ(wall.verdict.reason, "refused: planar");
  EXPECT_FALSE(wall.has_cylinder);
  const PickFit face = fit_at(s.duct, kStation + 1.8 * Horizontal(250));
  EXPECT_FALSE(face.verdict.confident) << face.verdict.reason;
  EXPECT_TRUE(face.verdict.refused()) << face.verdict.reason;
  const ElbowTruth& e = *s.truth.Object(s.elbow)->elbow;
  const Eigen::Vector3d centre = e.centre - origin;
  const Eigen::Vector3d v = e.plane_normal.cross(e.start_direction);
  const double a = 0.5 * e.angle_rad;
  const Eigen::Vector3d on_line = centre + e.bend_radius * (std::cos(a) * e.start_direction + std::sin(a) * v);
  Eigen::Vector3d out = on_line - centre;
  const PickFit extrados = fit_at(s.elbow, on_line + e.tube_radius * out.normalized());
  EXPECT_FALSE(extrados.verdict.confident) << extrados.verdict.reason;
  const PickFit nearest = fit_at(s.elbow, on_line + e.tube_radius * (kStation - on_line).normalized());
  EXPECT_FALSE(nearest.verdict.confident) << nearest.verdict.reason;
  auto empty = FitPick(s.cloud, *s.tree, s.scale, kStation + Eigen::Vector3d(0.3, 0.3, 0.3));
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->verdict.reason, "refused: too few points");
  std::printf("wall: %s | duct face: %s | elbow extrados: %s | elbow facing: %s\n", wall.verdict.reason.c_str(),
              face.verdict.reason.c_str(), extrados.verdict.reason.c_str(), nearest.verdict.reason.c_str());
}

TEST(PickFitTest, DegenerateInputIsATypedError) {
  PointCloud empty;
  std::vector<Eigen::Vector3f> none;
  const KdTree empty_tree(none);
  auto a = FitPick(empty, empty_tree, CloudScale{0.01, 0.001, 10}, {0, 0, 0});
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kInvalidData);
  fitting_testing::SampleSpec spec{0.005, 0.001, 0.0, 31};
  const PointCloud plane = fitting_testing::ToCloud(fitting_testing::PlanePoints({0, 0, 0}, {0, 0, 1}, 0.3, spec));
  const KdTree tree(plane.positions());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto b = FitPick(plane, tree, {nan, 0, 0});
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(b.error().message.find("pick"), std::string::npos);
  PickFitParams bad;
  bad.band_width = -1;
  auto c = FitPick(plane, tree, {0, 0, 0}, bad);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("band_width"), std::string::npos);
  auto d = FitPick(plane, tree, {0, 0, 0});  // a single plane: refused, not an error
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->verdict.reason, "refused: planar");
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 200; ++i) line.emplace_back(0.002f * static_cast<float>(i), 0.f, 0.f);
  const PointCloud collinear = fitting_testing::ToCloud(line);
  const KdTree line_tree(collinear.positions());
  auto e = FitPick(collinear, line_tree, CloudScale{0.002, 0.0005, 200}, {0.2, 0, 0});
  ASSERT_TRUE(e.ok());
  EXPECT_TRUE(e->verdict.refused()) << e->verdict.reason;
  EXPECT_FALSE(e->has_cylinder);
  EXPECT_EQ(FitPick(plane, line_tree, CloudScale{0.002, 0.0005, 200}, {0, 0, 0}).error().code, ErrorCode::kInvalidData);
}

TEST(PickFitTest, CancellationIsReported) {
  fitting_testing::SampleSpec spec{0.004, 0.001, 0.0, 32};
  const PointCloud pipe = fitting_testing::ToCloud(
      fitting_testing::CylinderPoints({0, 0, 0}, {1, 0, 0}, 0.1, 1.0, 0.0, kPi, spec));
  const KdTree tree(pipe.positions());
  const Progress cancel([](std::string_view, double) { return false; });
  auto r = FitPick(pipe, tree, CloudScale{0.004, 0.001, 100}, {0, 0, 0.1}, {}, cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
  auto ok = FitPick(pipe, tree, CloudScale{0.004, 0.001, 100}, {0, 0, 0.1});
  ASSERT_TRUE(ok.ok());
  EXPECT_TRUE(ok->verdict.confident) << ok->verdict.reason;
  EXPECT_NEAR(ok->cylinder.radius, 0.1, 0.0005);
}

}  // namespace
}  // namespace asbuilt
