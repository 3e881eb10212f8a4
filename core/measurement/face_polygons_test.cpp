#include "core/measurement/face_polygons.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/measurement/component_measurement.h"
#include "core/measurement/measurement_test_scenes.h"

namespace asbuilt {
namespace {

double Area(const std::vector<Eigen::Vector3d>& v, const Eigen::Vector3d& normal) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < v.size(); ++i) n += v[i].cross(v[(i + 1) % v.size()]);
  return 0.5 * n.dot(normal);
}

TEST(FacePolygons, ClosedBoxFacesAreItsRectanglesCounterClockwiseOutward) {
  const Eigen::Vector3d size(2.0, 1.0, 0.6), origin(500000.0, 4000000.0, 10.0);
  auto m = MeasureComponentCloud(
      measurement_testing::SampleBox(size, {true, true, true, true, true, true}, 0.02, 0.002, 8, origin),
      std::nullopt, {});
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  const auto faces = FacePolygons(m->tree);
  ASSERT_EQ(faces.size(), 6u);
  for (const auto& f : faces) {
    EXPECT_EQ(f.vertices.size(), 4u);
    EXPECT_FALSE(f.closed_by_gap);
    const Eigen::Vector3d n = m->tree.planes()[static_cast<size_t>(f.plane)].plane.normal;
    // Positive area about the outward normal: x*y, x*z or y*z of the box.
    std::vector<Eigen::Vector3d> local;
    for (const auto& v : f.vertices) local.push_back(v - origin);
    const double area = Area(local, n);
    const double expected = std::abs(n.x()) > 0.9 ? size.y() * size.z()
                            : std::abs(n.y()) > 0.9 ? size.x() * size.z()
                                                    : size.x() * size.y();
    EXPECT_NEAR(area, expected, 0.01);
  }
}

TEST(FacePolygons, FacesDownToAMissingBottomCloseAcrossTheGap) {
  auto m = MeasureComponentCloud(
      measurement_testing::SampleBox({2.0, 1.0, 0.6}, {true, true, true, true, false, true}, 0.02, 0.002, 9),
      std::nullopt, {});
  ASSERT_TRUE(m.ok());
  int gaps = 0;
  for (const auto& f : FacePolygons(m->tree)) gaps += f.closed_by_gap;
  EXPECT_EQ(gaps, 4);  // the four sides
}

}  // namespace
}  // namespace asbuilt
