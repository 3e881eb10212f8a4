#include "core/fitting/auto_cylinder_merge.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace asbuilt {
namespace {

using Eigen::Vector3d;

PipeSegment Piece(Vector3d point, Vector3d dir, double r, double start, double end) {
  return PipeSegment{Cylinder{point, dir.normalized(), r}, start, end};
}

TEST(AutoCylinderMerge, CoaxialPiecesOfOnePipeAreOneGroup) {
  const CoaxialTolerance tol;
  const PipeSegment a = Piece(Vector3d::Zero(), Vector3d::UnitX(), 0.0572, 0.0, 2.0);
  // The same pipe beyond a 0.6 m shadow, fitted 1 mm larger, axis 0.2 deg and 3 mm off.
  const PipeSegment b = Piece(Vector3d(0, 0.003, 0), Vector3d(1, std::tan(0.2 * M_PI / 180), 0), 0.0582, 2.6, 4.0);
  EXPECT_TRUE(SamePipe(a, b, tol));
  EXPECT_TRUE(SamePipe(b, a, tol));
  // A neighbour 2 cm clear of it: axes 0.134 m apart.
  EXPECT_FALSE(SamePipe(a, Piece(Vector3d(0, 0.1344, 0), Vector3d::UnitX(), 0.0572, 0.0, 2.0), tol));
  // A reducer to NPS 3 on the same axis.
  EXPECT_FALSE(SamePipe(a, Piece(Vector3d::Zero(), Vector3d::UnitX(), 0.04445, 2.2, 3.0), tol));
  // A branch at right angles.
  EXPECT_FALSE(SamePipe(a, Piece(Vector3d(1, 0, 0), Vector3d::UnitZ(), 0.0572, 0.0, 1.0), tol));
  // The same line 3 m further on.
  EXPECT_FALSE(SamePipe(a, Piece(Vector3d::Zero(), Vector3d::UnitX(), 0.0572, 5.0, 6.0), tol));
  // Opposite directions are the same axis.
  EXPECT_TRUE(SamePipe(a, Piece(Vector3d(3, 0, 0), -Vector3d::UnitX(), 0.0572, 0.0, 0.5), tol));
}

TEST(AutoCylinderMerge, GroupsAreConnectedComponents) {
  const std::vector<PipeSegment> pieces = {
      Piece(Vector3d::Zero(), Vector3d::UnitX(), 0.05, 0.0, 1.0),
      Piece(Vector3d(0, 0.5, 0), Vector3d::UnitX(), 0.05, 0.0, 1.0),
      Piece(Vector3d::Zero(), Vector3d::UnitX(), 0.05, 2.0, 3.0),  // joins 0 and 3 (gap 1 m each)
      Piece(Vector3d::Zero(), Vector3d::UnitX(), 0.05, 4.0, 5.0),
  };
  const auto groups = CoaxialGroups(pieces, CoaxialTolerance{});
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0], (std::vector<size_t>{0, 2, 3}));
  EXPECT_EQ(groups[1], (std::vector<size_t>{1}));
}

}  // namespace
}  // namespace asbuilt
