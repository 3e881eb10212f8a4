#include "core/synth/scene.h"

#include <gtest/gtest.h>

#include "core/synth/pipe_rack_scene.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

TEST(Scene, BvhIntersectMatchesBruteForce) {
  auto scene = BuildPipeRack({}, 3);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  Rng rng(1);
  const Eigen::AlignedBox3d box = scene->bounds();
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vector3d from(rng.Uniform(box.min().x(), box.max().x()), rng.Uniform(box.min().y(), box.max().y()),
                        rng.Uniform(0.1, box.max().z()));
    const Vector3d dir = Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const Ray ray{from, dir, 1e-6, 100.0};
    // Brute force over every surface of every object.
    double best = ray.t_max;
    int32_t best_object = kNoObject;
    for (const auto& obj : scene->objects()) {
      for (const auto& s : obj.surfaces) {
        Ray r = ray;
        r.t_max = best;
        if (auto h = s->Intersect(r)) {
          best = h->t;
          best_object = obj.truth.id;
        }
      }
    }
    const auto hit = scene->Intersect(ray);
    ASSERT_EQ(hit.has_value(), best_object != kNoObject) << i;
    EXPECT_EQ(scene->Occluded(ray), hit.has_value()) << i;
    if (!hit) continue;
    ++hits;
    EXPECT_EQ(hit->object_id, best_object) << i;
    EXPECT_DOUBLE_EQ(hit->t, best) << i;
  }
  EXPECT_GT(hits, 1000);
}

TEST(Scene, TruthIsGlobal) {
  PipeRackOptions options;
  options.origin = Vector3d(500000.0, 4000000.0, 100.0);
  auto scene = BuildPipeRack(options, 3);
  ASSERT_TRUE(scene.ok());
  const SceneTruth truth = scene->Truth();
  EXPECT_EQ(truth.origin, options.origin);
  EXPECT_DOUBLE_EQ(truth.ground_z, 100.0);
  for (const auto& o : truth.objects) {
    const SceneObject& local = scene->object(o.id);
    EXPECT_NEAR((o.bounds.min - local.truth.bounds.min - options.origin).norm(), 0.0, 1e-6);
    for (size_t f = 0; f < o.faces.size(); ++f) {
      // A local vertex on the local plane is, shifted, on the global plane.
      const Vector3d v = local.truth.faces[f].vertices[0] + options.origin;
      EXPECT_NEAR(o.faces[f].normal.dot(v) + o.faces[f].d, 0.0, 1e-6);
    }
    if (o.cylinder) {
      EXPECT_NEAR((o.cylinder->axis_point - local.truth.cylinder->axis_point - options.origin).norm(), 0, 1e-6);
    }
  }
}

}  // namespace
}  // namespace asbuilt::synth
