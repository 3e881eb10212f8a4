#include "core/synth/precast_yard_scene.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

bool IsComponent(const ObjectTruth& o) {
  return o.type == ObjectType::kPrecastBeam || o.type == ObjectType::kBentCap;
}

TEST(PrecastYardScene, ComponentsStandOnTheGroundWithRebarOnTop) {
  auto scene = BuildPrecastYard({}, 1);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  int components = 0, rebar = 0;
  for (const auto& o : scene->objects()) {
    const ObjectTruth& t = o.truth;
    if (IsComponent(t)) {
      ++components;
      int on_ground = 0;
      for (const auto& f : t.faces) {
        if (!f.on_ground) continue;
        ++on_ground;
        EXPECT_EQ(f.name, "bottom");
        EXPECT_NEAR(f.normal.z(), -1.0, 1e-12);
        EXPECT_NEAR(f.d, 0.0, 1e-12);  // z = 0
      }
      EXPECT_EQ(on_ground, 1) << t.name;
      EXPECT_NEAR(t.bounds.min.z(), 0.0, 1e-6);
    }
    if (t.type == ObjectType::kRebar) {
      ++rebar;
      ASSERT_TRUE(t.cylinder);
      ASSERT_EQ(t.connected_to.size(), 1u);
      // Embedded 0.1 m into its host's top, sticking out above it.
      const ObjectTruth& host = scene->object(t.connected_to[0]).truth;
      EXPECT_NEAR(t.cylinder->axis_point.z(), host.bounds.max.z() - 0.1, 1e-9);
      EXPECT_GT(t.cylinder->axis_point.z() + t.cylinder->length, host.bounds.max.z() + 0.1);
    }
  }
  EXPECT_EQ(components, 4);
  EXPECT_GT(rebar, 20);
}

TEST(PrecastYardScene, CornersAreIntersectionsOfTheirThreePlanes) {
  auto scene = BuildPrecastYard({}, 2);
  ASSERT_TRUE(scene.ok());
  const SceneTruth truth = scene->Truth();
  int corners = 0;
  for (const auto& t : truth.objects) {
    if (!IsComponent(t)) continue;
    for (const auto& c : t.corners) {
      Eigen::Matrix3d n;
      Vector3d d;
      for (int k = 0; k < 3; ++k) {
        const FaceTruth* f = t.Face(c.faces[k]);
        ASSERT_NE(f, nullptr);
        n.row(k) = f->normal.transpose();
        d[k] = -f->d;
      }
      ASSERT_GT(std::abs(n.determinant()), 1e-6) << t.name;  // three independent planes
      const Vector3d solved = n.fullPivLu().solve(d);
      EXPECT_LT((solved - c.position).norm(), 1e-9) << t.name;
      ++corners;
    }
  }
  EXPECT_GT(corners, 30);
}

TEST(PrecastYardScene, EdgesLieOnTheirTwoPlanesAndFacesAreClosed) {
  auto scene = BuildPrecastYard({}, 3);
  ASSERT_TRUE(scene.ok());
  for (const auto& t : scene->Truth().objects) {
    if (!IsComponent(t)) continue;
    const size_t n = t.prism->section.size();
    EXPECT_EQ(t.faces.size(), n + 2);
    EXPECT_EQ(t.edges.size(), 3 * n);
    EXPECT_EQ(t.corners.size(), 2 * n);
    for (const auto& e : t.edges) {
      for (int id : e.faces) {
        const FaceTruth* f = t.Face(id);
        ASSERT_NE(f, nullptr);
        EXPECT_NEAR(f->normal.dot(e.start) + f->d, 0.0, 1e-9);
        EXPECT_NEAR(f->normal.dot(e.end) + f->d, 0.0, 1e-9);
      }
      EXPECT_GT((e.end - e.start).norm(), 0.05);
    }
    for (const auto& f : t.faces) {
      EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
      for (const auto& v : f.vertices) EXPECT_NEAR(f.normal.dot(v) + f.d, 0.0, 1e-9);
    }
  }
}

TEST(PrecastYardScene, BentCapsHaveReentrantCorners) {
  PrecastYardOptions options;
  options.beams = 1;
  options.bent_caps = 2;  // one inverted-T, one hammerhead
  auto scene = BuildPrecastYard(options, 4);
  ASSERT_TRUE(scene.ok());
  for (const auto& o : scene->objects()) {
    const ObjectTruth& t = o.truth;
    if (!IsComponent(t)) continue;
    int reentrant_corners = 0, reentrant_edges = 0;
    for (const auto& c : t.corners) reentrant_corners += c.reentrant;
    for (const auto& e : t.edges) reentrant_edges += e.reentrant;
    if (t.type == ObjectType::kPrecastBeam) {
      EXPECT_EQ(reentrant_corners, 0) << t.name;  // trapezoids are convex
    } else {
      EXPECT_EQ(reentrant_corners, 4) << t.name;  // 2 reflex section vertices x 2 ends
      EXPECT_EQ(reentrant_edges, 2) << t.name;
    }
    // Independent check of the flag: a probe just off the edge along the sum
    // of the face normals is nearest to the edge line when the edge is convex
    // (distance e |na + nb|), but to the faces when it is re-entrant
    // (distance e (1 + na . nb)).
    const double e = 1e-3;
    for (const auto& edge : t.edges) {
      const FaceTruth* a = t.Face(edge.faces[0]);
      const FaceTruth* b = t.Face(edge.faces[1]);
      const double c = a->normal.dot(b->normal);
      const Vector3d probe = 0.5 * (edge.start + edge.end) + e * (a->normal + b->normal);
      const double expected = edge.reentrant ? e * (1 + c) : e * std::sqrt(2 + 2 * c);
      EXPECT_NEAR(o.surfaces[0]->Distance(probe), expected, 1e-9) << t.name;
    }
  }
}

TEST(PrecastYardScene, RejectsAbsurdOptionsNamingThem) {
  PrecastYardOptions o;
  o.beams = o.bent_caps = 0;
  auto r = BuildPrecastYard(o, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("beams"), std::string::npos);
  o = {};
  o.origin = Vector3d(0, std::numeric_limits<double>::infinity(), 0);
  r = BuildPrecastYard(o, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("origin"), std::string::npos);
  o = {};
  o.rebar_spacing_m = 0.0;
  r = BuildPrecastYard(o, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("rebar_spacing_m"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::synth
