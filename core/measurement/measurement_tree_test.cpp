#include "core/measurement/measurement_tree.h"

#include <gtest/gtest.h>

namespace asbuilt {
namespace {

MeasurementTree ThreePlanes() {
  MeasurementTree tree(Eigen::Vector3d(500000, 4000000, 0));
  for (int i = 0; i < 3; ++i) {
    PlaneNode p;
    p.plane.normal = Eigen::Vector3d::Unit(i);
    tree.AddPlane(p);
  }
  for (auto [a, b] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
    LineNode l;
    l.id = MakeLineId(b, a);
    l.direction = Eigen::Vector3d::Unit(3 - a - b);
    EXPECT_TRUE(tree.AddLine(l).ok());
  }
  return tree;
}

TEST(MeasurementTree, IdsFollowThePaperAndNodesAreChildrenOfTheirParents) {
  EXPECT_EQ(MakeLineId(4, 1), (LineId{1, 4}));
  EXPECT_EQ(MakeCornerId(7, 1, 4), (CornerId{1, 4, 7}));
  EXPECT_EQ(ToString(CornerId{1, 4, 7}), "{1,4,7}");
  MeasurementTree tree = ThreePlanes();
  EXPECT_EQ(tree.planes()[2].id, 2);
  ASSERT_TRUE(tree.AddCorner({{0, 1, 2}, Eigen::Vector3d::Zero()}).ok());
  EXPECT_EQ(tree.FindPlane(0)->lines.size(), 2u);
  EXPECT_EQ(tree.FindLine({1, 2})->corners.size(), 1u);
  EXPECT_NE(tree.FindCorner({0, 1, 2}), nullptr);
  EXPECT_EQ(tree.Global(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(500001, 4000002, 3));
}

TEST(MeasurementTree, RefusesNodesWithoutParentsAndDuplicates) {
  MeasurementTree tree = ThreePlanes();
  LineNode orphan;
  orphan.id = {0, 9};
  EXPECT_EQ(tree.AddLine(orphan).error().code, ErrorCode::kInvalidArgument);
  LineNode again;
  again.id = {0, 1};
  EXPECT_EQ(tree.AddLine(again).error().code, ErrorCode::kInvalidArgument);
  PlaneNode p;
  tree.AddPlane(p);  // plane 3, no lines
  auto missing = tree.AddCorner({{0, 1, 3}, Eigen::Vector3d::Zero()});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("{0,3}"), std::string::npos);
  ASSERT_TRUE(tree.AddCorner({{0, 1, 2}, Eigen::Vector3d::Zero()}).ok());
  EXPECT_FALSE(tree.AddCorner({{0, 1, 2}, Eigen::Vector3d::Zero()}).ok());
}

TEST(MeasurementTree, RemovingALineTakesItsCornersAndOpensTheirEdges) {
  MeasurementTree tree = ThreePlanes();
  ASSERT_TRUE(tree.AddCorner({{0, 1, 2}, Eigen::Vector3d::Zero()}).ok());
  tree.AddEdge({{0, 1}, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), CornerId{0, 1, 2}, std::nullopt, 0, 1});
  tree.AddEdge({{0, 2}, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), CornerId{0, 1, 2}, std::nullopt, 0, 1});
  tree.RemoveLine({1, 2});
  EXPECT_EQ(tree.FindLine({1, 2}), nullptr);
  EXPECT_EQ(tree.FindCorner({0, 1, 2}), nullptr);
  EXPECT_TRUE(tree.FindLine({0, 1})->corners.empty());
  EXPECT_EQ(tree.FindPlane(1)->lines.size(), 1u);
  ASSERT_EQ(tree.edges().size(), 2u);
  EXPECT_FALSE(tree.edges()[0].start_corner.has_value());
  EXPECT_FALSE(tree.partial());
  tree.MarkPartial("test");
  EXPECT_TRUE(tree.partial());
}

}  // namespace
}  // namespace asbuilt
