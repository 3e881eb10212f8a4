#include "core/synth/mep_run_router.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/bim/mep_component_geometry.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

// A 20 x 10 m bay with one column at x = 10 in the run's path.
MepLayout Bay() {
  MepLayout l;
  l.width = 20;
  l.depth = 10;
  l.storey_height = 4;
  l.zone_top = 3.55;
  l.zone_bottom = 2.6;
  l.run_clearance = 0.2;
  l.structure_clearance = 0.2;
  l.obstacles.emplace_back(Vector3d(9.8, 4.8, 0), Vector3d(10.2, 5.2, 3.6));
  l.runs.push_back({"P-01", false, {}, {}});
  return l;
}

const MepSize& Nps(const char* nominal) {
  for (const auto& s : MepPipeSizes()) {
    if (s.nominal == nominal) return s;
  }
  return MepPipeSizes().front();
}

TEST(MepRunRouter, StopsClearOfAnObstacleAndRefusesToHitIt) {
  MepLayout l = Bay();
  MepRunRouter r(l, 0, Nps("NPS 4"), Vector3d(1, 5, 3), Vector3d::UnitX(), true);
  const double free = r.FreeLength(15.0);
  // Column face at 9.8, clearance 0.2: the pipe may reach 9.6 (within 1 cm).
  EXPECT_NEAR(1.0 + free, 9.6, 0.011);
  EXPECT_EQ(r.Straight(12.0), -1);
  EXPECT_TRUE(l.design.components.empty());
  ASSERT_GE(r.Straight(free), 0);
  EXPECT_EQ(l.design.components.size(), 1u);
  EXPECT_EQ(l.runs[0].main_line.size(), 1u);
}

TEST(MepRunRouter, PiecesAreConnectedThroughCoincidingPorts) {
  MepLayout l = Bay();
  MepRunRouter r(l, 0, Nps("NPS 6"), Vector3d(1, 2, 3), Vector3d::UnitX(), true);
  ASSERT_GE(r.Straight(2.0), 0);
  auto branch = r.Tee(Vector3d::UnitY(), Nps("NPS 4"));
  ASSERT_TRUE(branch.has_value());
  ASSERT_GE(r.Reduce(Nps("NPS 5")), 0);
  ASSERT_GE(r.Straight(1.0), 0);
  ASSERT_GE(branch->Straight(1.5), 0);
  ASSERT_GE(branch->Bend(Vector3d::UnitX()), 0);
  ASSERT_GE(branch->Straight(1.0), 0);
  ASSERT_EQ(l.design.connections.size(), l.design.components.size() - 1);
  for (const auto& c : l.design.connections) {
    const auto& a = l.design.components[static_cast<size_t>(c.a)];
    const auto& b = l.design.components[static_cast<size_t>(c.b)];
    double nearest = 1e9, facing = 1e9;
    for (const auto& pa : a.ports) {
      for (const auto& pb : b.ports) {
        if ((pa.position - pb.position).norm() < nearest) {
          nearest = (pa.position - pb.position).norm();
          facing = (pa.direction + pb.direction).norm();  // opposite outward axes
        }
      }
    }
    EXPECT_LT(nearest, 1e-12);
    EXPECT_LT(facing, 1e-12);
  }
  // B16.9: the tee's run is 2 C long, the branch port C from the centre;
  // the elbow's ports are one LR radius from the corner.
  const auto& tee = l.design.components[1];
  EXPECT_NEAR((tee.ports[1].position - tee.ports[0].position).norm(), 2 * Nps("NPS 6").tee_centre_to_end, 1e-12);
  EXPECT_NEAR((tee.ports[2].position - tee.start).norm(), Nps("NPS 6").tee_centre_to_end, 1e-12);
  EXPECT_NEAR(tee.section2.radius, Nps("NPS 4").section.radius, 1e-12);
  for (const auto& c : l.design.components) {
    EXPECT_TRUE(bim::SolidsOf(c).ok()) << c.name;
    if (c.fitting == bim::FittingKind::kElbow) {
      EXPECT_NEAR((c.ports[0].position - c.start).norm(), c.bend_radius, 1e-12);
      EXPECT_NEAR(c.bend_angle, std::numbers::pi / 2, 1e-12);
    }
  }
}

TEST(MepRunRouter, StaysInsideTheZoneAndRollsBack) {
  MepLayout l = Bay();
  MepRunRouter r(l, 0, Nps("NPS 4"), Vector3d(1, 2, 3), Vector3d::UnitX(), true);
  ASSERT_GE(r.Straight(2.0), 0);
  const MepLayoutMark mark = Mark(l, 0);
  const MepRunRouter before = r;
  EXPECT_EQ(r.Bend(-Vector3d::UnitZ()), 1);  // the elbow itself fits in the zone...
  EXPECT_EQ(r.Straight(1.0), -1);                                // ...a riser below the zone does not
  r.AllowDownTo(1.5);
  EXPECT_GE(r.Straight(1.0), 0);
  Rollback(l, 0, mark);
  r = before;
  EXPECT_EQ(l.design.components.size(), 1u);
  EXPECT_EQ(l.design.connections.size(), 0u);
  EXPECT_EQ(l.runs[0].components.size(), 1u);
  EXPECT_EQ(r.last(), 0);
}

TEST(MepRunRouter, AnotherRunKeepsItsClearance) {
  MepLayout l = Bay();
  MepRunRouter first(l, 0, Nps("NPS 4"), Vector3d(1, 2, 3), Vector3d::UnitX(), true);
  ASSERT_GE(first.Straight(5.0), 0);
  l.runs.push_back({"P-02", false, {}, {}});
  // Parallel, 0.25 m apart axis to axis: the gap (0.25 - 2 r = 0.136) is under the clearance.
  MepRunRouter close(l, 1, Nps("NPS 4"), Vector3d(1, 2.25, 3), Vector3d::UnitX(), true);
  EXPECT_EQ(close.Straight(3.0), -1);
  MepRunRouter far(l, 1, Nps("NPS 4"), Vector3d(1, 2.45, 3), Vector3d::UnitX(), true);
  EXPECT_GE(far.Straight(3.0), 0);
}

}  // namespace
}  // namespace asbuilt::synth
