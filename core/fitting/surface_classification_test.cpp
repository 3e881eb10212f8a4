#include "core/fitting/surface_classification.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/fitting/fitting_test_scenes.h"

namespace asbuilt {
namespace {

using namespace fitting_testing;
constexpr double kPi = std::numbers::pi;

SurfaceClassification Classify(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3d& pick,
                               const SampleSpec& spec) {
  const KdTree tree(pts);
  auto s = FitLocalSurface(tree, pick, CloudScale{spec.spacing, spec.noise, 1000});
  EXPECT_TRUE(s.ok());
  return ClassifySurface(*s);
}

TEST(SurfaceClassificationTest, CylindersOfManySizesAreConfidentPipes) {
  for (const double r : {0.03, 0.06, 0.15, 0.3}) {
    SampleSpec spec{0.004, 0.002, 0.0, 11};
    const auto pts = CylinderPoints({0, 0, 0}, Eigen::Vector3d::UnitX(), r, 1.0, 0.0, kPi, spec);
    const auto c = Classify(pts, {0.0, 0.0, r}, spec);
    EXPECT_EQ(c.kind, SurfaceKind::kCylinder) << r << " " << c.verdict.reason;
    EXPECT_TRUE(c.verdict.confident) << r << " " << c.verdict.reason;
  }
}

TEST(SurfaceClassificationTest, WallIsRefusedAsPlanar) {
  SampleSpec spec{0.005, 0.002, 0.0, 12};
  const auto pts = PlanePoints({0, 0, 0}, Eigen::Vector3d::UnitY(), 1.0, spec);
  const auto c = Classify(pts, {0.1, 0.0, 0.2}, spec);
  EXPECT_EQ(c.kind, SurfaceKind::kPlane);
  EXPECT_EQ(c.verdict.reason, "refused: planar");
}

TEST(SurfaceClassificationTest, ElbowIsRefusedAsDoublyCurved) {
  SampleSpec spec{0.003, 0.001, 0.0, 13};
  // 4" long-radius elbow (tube r 57 mm, bend 152 mm): extrados and intrados.
  const auto pts = TorusPoints({0, 0, 0}, 0.152, 0.057, 0.0, kPi / 2, -kPi, kPi, spec);
  for (const double theta : {0.0, 0.5, kPi - 0.3}) {
    const Eigen::Vector3d radial(std::cos(0.7), std::sin(0.7), 0);
    const Eigen::Vector3d pick = 0.152 * radial + 0.057 * (std::cos(theta) * radial + std::sin(theta) * Eigen::Vector3d::UnitZ());
    const auto c = Classify(pts, pick, spec);
    EXPECT_FALSE(c.verdict.confident) << theta;
    EXPECT_EQ(c.verdict.reason, "refused: not cylindrical (doubly curved)") << theta;
  }
}

TEST(SurfaceClassificationTest, BoxEdgeIsNotAPipe) {
  SampleSpec spec{0.004, 0.001, 0.0, 14};
  auto pts = PlanePoints({0, 0, 0.2}, Eigen::Vector3d::UnitZ(), 0.2, spec);  // top face z = 0.2
  auto side = PlanePoints({0, 0.2, 0}, Eigen::Vector3d::UnitY(), 0.2, spec);   // side face y = 0.2
  std::vector<Eigen::Vector3f> box;
  for (const auto& p : pts) if (p.y() <= 0.2f) box.push_back(p);
  for (const auto& p : side) if (p.z() <= 0.2f) box.push_back(p);
  const auto edge = Classify(box, {0.0, 0.2, 0.2}, spec);
  EXPECT_FALSE(edge.verdict.confident) << edge.verdict.reason;
  const auto face = Classify(box, {0.0, 0.0, 0.2}, spec);
  EXPECT_EQ(face.verdict.reason, "refused: planar");
}

TEST(SurfaceClassificationTest, EmptySpaceIsRefusedForTooFewPoints) {
  SampleSpec spec;
  const auto pts = PlanePoints({0, 0, 0}, Eigen::Vector3d::UnitZ(), 0.2, spec);
  const auto c = Classify(pts, {3, 0, 0}, spec);
  EXPECT_EQ(c.verdict.reason, "refused: too few points");
  EXPECT_EQ(ClassifySurface(LocalSurface{}).verdict.reason, "refused: too few points");
}

}  // namespace
}  // namespace asbuilt
