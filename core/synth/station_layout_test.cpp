#include "core/synth/station_layout.h"

#include <gtest/gtest.h>

#include "core/synth/pipe_rack_scene.h"
#include "core/synth/precast_yard_scene.h"

namespace asbuilt::synth {
namespace {

TEST(StationLayout, DefaultsFirstThenLinesOrRings) {
  const Scene rack = std::move(BuildPipeRack({}, 1)).value();
  EXPECT_TRUE(SuggestStations(rack, 0).empty());
  EXPECT_EQ(SuggestStations(rack, 1), std::vector<Eigen::Vector3d>{rack.default_stations()[0]});
  const auto five = SuggestStations(rack, 5);
  ASSERT_EQ(five.size(), 5u);
  for (const auto& s : five) {
    // In front of the clutter band (which starts 2.2 m before the rack's
    // front columns, the first default sits 4 m before them), at tripod height.
    EXPECT_LT(s.y(), rack.default_stations()[0].y() + 1.5);
    EXPECT_NEAR(s.z(), 1.6, 1e-9);
    EXPECT_GT(s.x(), -3.0);
    EXPECT_LT(s.x(), 15.0);
    EXPECT_FALSE(rack.Occluded({s, Eigen::Vector3d::UnitZ(), 0.0, 0.05}));  // not inside anything
  }
  const Scene yard = std::move(BuildPrecastYard({}, 1)).value();
  const auto ring = SuggestStations(yard, 7);
  ASSERT_EQ(ring.size(), 7u);
  for (const auto& s : ring) {
    EXPECT_NEAR(s.z(), 1.6, 1e-9);
    // Outside every component's bounds.
    for (const auto& o : yard.objects()) {
      if (o.truth.type == ObjectType::kGround) continue;
      const bool inside = (s.array() >= o.truth.bounds.min.array()).all() && (s.array() <= o.truth.bounds.max.array()).all();
      EXPECT_FALSE(inside) << o.truth.name;
    }
  }
}

}  // namespace
}  // namespace asbuilt::synth
