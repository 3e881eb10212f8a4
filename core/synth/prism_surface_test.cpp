#include "core/synth/prism_surface.h"

#include <gtest/gtest.h>

#include "core/synth/sections.h"
#include "core/synth/surface_test_util.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

// HEB 300-like beam along x: section in (y, z), depth 0.3, width 0.3.
PrismSurface Beam() {
  return PrismSurface::Create(ISection(0.3, 0.3, 0.011, 0.019), Vector3d(0, 0, 0), Vector3d::UnitX(),
                              Vector3d::UnitY(), 4.0)
      .value();
}

TEST(PrismSurface, FacesAreOutwardAndCoverTheSection) {
  const PrismSurface beam = Beam();
  ASSERT_EQ(beam.faces().size(), 14u);
  EXPECT_NEAR((beam.faces()[0].normal() + Vector3d::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((beam.faces()[1].normal() - Vector3d::UnitX()).norm(), 0.0, 1e-12);
  // Section vertex 0 -> 1 is the bottom flange underside: normal -z.
  EXPECT_NEAR((beam.faces()[2].normal() + Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  const double section_area = 2 * 0.3 * 0.019 + 0.011 * (0.3 - 2 * 0.019);
  EXPECT_NEAR(beam.faces()[0].Area(), section_area, 1e-12);
  double perimeter = 0;
  for (size_t i = 0; i < beam.section().size(); ++i) {
    perimeter += (beam.section()[(i + 1) % 12] - beam.section()[i]).norm();
  }
  EXPECT_NEAR(beam.Area(), 2 * section_area + 4.0 * perimeter, 1e-9);
}

TEST(PrismSurface, RayHitsMatchAnalyticAnswers) {
  const PrismSurface beam = Beam();
  // Down onto the top flange at y = 0.1.
  auto hit = beam.Intersect({Vector3d(1, 0.1, 5), -Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5 - 0.15, 1e-12);
  EXPECT_NEAR((hit->normal - Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  // Sideways between the flanges: onto the web at y = -0.0055.
  hit = beam.Intersect({Vector3d(1, -5, 0.0), Vector3d::UnitY()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5 - 0.0055, 1e-12);
  EXPECT_NEAR((hit->normal + Vector3d::UnitY()).norm(), 0.0, 1e-12);
  // Along the axis: the start cap, at the flange.
  hit = beam.Intersect({Vector3d(-2, 0.1, 0.14), Vector3d::UnitX()});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, 0);
  EXPECT_NEAR(hit->t, 2.0, 1e-12);
  // Along the axis through the gap beside the web: no hit at all.
  EXPECT_FALSE(beam.Intersect({Vector3d(-2, 0.1, 0.0), Vector3d::UnitX()}));
  EXPECT_FALSE(beam.Intersect({Vector3d(5, 0.1, 5), -Vector3d::UnitZ()}));  // beyond the end
}

TEST(PrismSurface, DistanceIsExactOnConstructedPoints) {
  const PrismSurface beam = Beam();
  EXPECT_NEAR(beam.Distance({1, 0.1, 0.25}), 0.1, 1e-12);    // above the top flange
  EXPECT_NEAR(beam.Distance({1, 0.1, 0.0}), 0.1 - 0.0055, 1e-12);  // beside the web
  EXPECT_NEAR(beam.Distance({1, 0.1, 0.1}), 0.15 - 0.019 - 0.1, 1e-12);  // under the top flange
  EXPECT_NEAR(beam.Distance({-0.3, 0.0, 0.0}), 0.3, 1e-12);  // before the start cap
  EXPECT_NEAR(beam.Distance({4.3, 0.15 + 0.4, 0.15}), 0.5, 1e-12);  // off an end edge
}

TEST(PrismSurface, IntersectAgreesWithSphereTracing) {
  testing::ExpectIntersectMatchesSphereTrace(Beam(), 51, 3000);
  const auto cap = PrismSurface::Create(HammerheadSection(6, 2.5, 1.6, 0.8, 0.4, 0.3), Vector3d(1, 2, 0),
                                        Vector3d(0.2, 1, 0), Vector3d(1, -0.2, 0.1), 1.8)
                       .value();
  testing::ExpectIntersectMatchesSphereTrace(cap, 52, 3000);
}

TEST(PrismSurface, SamplesAreOnTheSurfaceAndUniformByArea) {
  const auto p = PrismSurface::Create(InvertedTeeSection(1.6, 0.4, 1.0, 1.2), Vector3d::Zero(),
                                      Vector3d::UnitX(), Vector3d::UnitY(), 3.0)
                     .value();
  Rng rng(10);
  std::vector<SurfaceSample> samples;
  p.SampleSurface(rng, 5000.0, samples);
  testing::ExpectSamplesOnSurface(p, samples);
  std::vector<double> observed(p.faces().size(), 0.0), expected;
  for (const auto& s : samples) {
    ++observed[static_cast<size_t>(s.part)];
    // Each sample is on its own face, with that face's normal.
    ASSERT_LT(p.faces()[static_cast<size_t>(s.part)].Distance(s.position), 1e-9);
    ASSERT_NEAR((s.normal - p.faces()[static_cast<size_t>(s.part)].normal()).norm(), 0.0, 1e-12);
  }
  for (const auto& f : p.faces()) expected.push_back(static_cast<double>(samples.size()) * f.Area() / p.Area());
  testing::ExpectChiSquareUniform(observed, expected);
}

TEST(PrismSurface, RejectsDegenerateParameters) {
  EXPECT_EQ(PrismSurface::Create(RectangleSection(1, 1), Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 0)
                .error()
                .code,
            ErrorCode::kInvalidArgument);
  EXPECT_FALSE(PrismSurface::Create({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, Vector3d::Zero(), Vector3d::UnitX(),
                                    Vector3d::UnitY(), 1)
                   .ok());
  EXPECT_FALSE(PrismSurface::Create(RectangleSection(1, 1), Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitX(), 1)
                   .ok());
}

TEST(PrismSurface, ClockwiseSectionsAreReordered) {
  Ring2d cw = RectangleSection(1, 1);
  std::reverse(cw.begin(), cw.end());
  const auto p = PrismSurface::Create(cw, Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitX(), 1).value();
  EXPECT_GT(SignedArea(p.section()), 0.0);
  EXPECT_NEAR((p.faces()[0].normal() + Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace asbuilt::synth
