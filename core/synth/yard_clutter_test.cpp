#include "core/synth/yard_clutter.h"

#include <gtest/gtest.h>

#include "core/synth/precast_yard_scene.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {
namespace {

TEST(YardClutter, ItemsStandOnTheGroundClearOfTheComponentsAndOfEachOther) {
  PrecastYardOptions o;
  o.beams = 1;
  o.bent_caps = 1;
  o.clutter = 12;
  auto scene = BuildPrecastYard(o, 8);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  std::vector<Bounds3d> components, clutter;
  for (const SceneObject& obj : scene->objects()) {
    if (obj.truth.type == ObjectType::kClutter) clutter.push_back(obj.truth.bounds);
    if (obj.truth.type == ObjectType::kBentCap || obj.truth.type == ObjectType::kPrecastBeam) {
      components.push_back(obj.truth.bounds);
    }
  }
  EXPECT_EQ(clutter.size(), 12u);
  const auto disjoint = [](const Bounds3d& a, const Bounds3d& b, double gap) {
    return a.max.x() + gap <= b.min.x() || b.max.x() + gap <= a.min.x() || a.max.y() + gap <= b.min.y() ||
           b.max.y() + gap <= a.min.y();
  };
  for (size_t i = 0; i < clutter.size(); ++i) {
    EXPECT_NEAR(clutter[i].min.z(), scene->ground_z(), 1e-9) << i;  // standing on the ground
    EXPECT_LT(clutter[i].max.z(), 1.1) << i;
    for (const Bounds3d& c : components) EXPECT_TRUE(disjoint(clutter[i], c, 0.8 - 1e-9)) << i;
    for (size_t j = i + 1; j < clutter.size(); ++j) EXPECT_TRUE(disjoint(clutter[i], clutter[j], 0.0)) << i << " " << j;
  }
}

TEST(YardClutter, NoClutterLeavesTheYardAsItWasAndBadCountsAreRefused) {
  PrecastYardOptions o;
  auto plain = BuildPrecastYard(o, 8);
  ASSERT_TRUE(plain.ok());
  for (const SceneObject& obj : plain->objects()) EXPECT_NE(obj.truth.type, ObjectType::kClutter);
  o.clutter = 5000;
  auto bad = BuildPrecastYard(o, 8);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("count"), std::string::npos);
  Scene scene("s", 1, Eigen::Vector3d::Zero());
  Rng rng(1);
  EXPECT_EQ(AddYardClutter(scene, Eigen::AlignedBox2d(), 3, 0.5, rng).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt::synth
