#include "core/segmentation/surface_preparation.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/kdtree.h"
#include "core/geometry/normal_estimation.h"
#include "core/segmentation/segmentation_test_scenes.h"

namespace asbuilt {
namespace {

// The Z-order working copy is invisible: normals equal EstimateNormals' PCA
// with the same k, and the regions equal GrowRegions on the cloud's own order.
TEST(SurfacePreparation, SameAsNormalsThenRegionGrowingInTheCloudsOrder) {
  auto s = segmentation_testing::ScanRack(0.5, 6, Eigen::Vector3d(500000, 4000000, 100));
  PointCloud reference = s.cloud;
  auto prep = PrepareSurfaces(s.cloud);
  ASSERT_TRUE(prep.ok()) << prep.error().ToString();
  ASSERT_EQ(s.cloud.normals().size(), s.cloud.size());

  NormalOptions no;
  no.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
  no.neighborhood.k = 50;
  no.neighborhood.min_neighbors = 3;
  no.model = NormalModel::kPlane;
  const KdTree tree(reference.positions());
  ASSERT_TRUE(EstimateNormals(reference, tree, no).ok());
  size_t different = 0;
  for (size_t i = 0; i < s.cloud.size(); ++i) {
    const Eigen::Vector3f a = s.cloud.normals()[i], b = reference.normals()[i];
    if (!a.allFinite() || !b.allFinite()) {
      different += a.allFinite() != b.allFinite();
      continue;
    }
    different += std::abs(a.dot(b)) < 0.99999f || std::abs(s.cloud.curvature()[i] - reference.curvature()[i]) > 1e-6f;
  }
  EXPECT_EQ(different, 0u);

  // Region growing on the same normals, through the cloud-order entry point.
  PointCloud same = s.cloud;
  RegionGrowingOptions o;
  o.curvature_threshold = prep->regions.curvature_threshold;
  auto direct = GrowRegions(same, tree, o);
  ASSERT_TRUE(direct.ok()) << direct.error().ToString();
  EXPECT_EQ(direct->labels, prep->regions.labels);
  EXPECT_EQ(direct->regions, prep->regions.regions);
  EXPECT_GE(prep->regions.regions.size(), 3u);

  // The overload with the caller's tree works in the cloud's order: same result.
  PointCloud again = reference;
  auto in_place = PrepareSurfaces(again, tree);
  ASSERT_TRUE(in_place.ok()) << in_place.error().ToString();
  EXPECT_EQ(in_place->regions.labels, prep->regions.labels);
  const PointCloud other = testing::PlaneGrid(5, 5, 0.01, 0.0, 1);
  const KdTree other_tree(other.positions());
  EXPECT_EQ(PrepareSurfaces(again, other_tree).error().code, ErrorCode::kInvalidArgument);
  EXPECT_GT(prep->scale.noise, 0.0005);
  EXPECT_LT(prep->scale.noise, 0.004);  // 2 mm range noise
}

TEST(SurfacePreparation, DegenerateInputsGiveTypedErrors) {
  PointCloud empty;
  EXPECT_EQ(PrepareSurfaces(empty).error().code, ErrorCode::kInvalidData);
  PointCloud tiny = testing::PlaneGrid(3, 3, 0.01, 0.0, 1);
  EXPECT_EQ(PrepareSurfaces(tiny).error().code, ErrorCode::kDegenerate);
  PointCloud nan = testing::PlaneGrid(10, 10, 0.01, 0.001, 1);
  nan.positions()[5].z() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(PrepareSurfaces(nan).error().code, ErrorCode::kInvalidData);
  PointCloud plane = testing::PlaneGrid(10, 10, 0.01, 0.001, 1);
  SurfacePreparationOptions bad;
  bad.regions.k = 2;
  EXPECT_EQ(PrepareSurfaces(plane, bad).error().code, ErrorCode::kInvalidArgument);
  const Progress cancel([](std::string_view, double) { return false; }, std::chrono::milliseconds(0));
  EXPECT_EQ(PrepareSurfaces(plane, {}, cancel).error().code, ErrorCode::kCancelled);
}

TEST(SurfacePreparation, NormalsFaceTheViewpoint) {
  PointCloud plane = testing::PlaneGrid(40, 40, 0.01, 0.0005, 4, Eigen::Vector3d(500000, 4000000, 100));
  SurfacePreparationOptions o;
  o.viewpoint = Eigen::Vector3d(500000.2, 4000000.2, 95.0);  // below the plane
  auto prep = PrepareSurfaces(plane, o);
  ASSERT_TRUE(prep.ok()) << prep.error().ToString();
  for (const auto& n : plane.normals()) EXPECT_LT(n.z(), -0.99f);
  ASSERT_EQ(prep->regions.regions.size(), 1u);
  EXPECT_EQ(prep->regions.regions[0].size(), plane.size());
}

}  // namespace
}  // namespace asbuilt
