#include "core/measurement/uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/measurement/component_measurement.h"
#include "core/measurement/measurement_test_scenes.h"

namespace asbuilt {
namespace {

TEST(Uncertainty, PerturbationMovesOneParameterByItsSigma) {
  PlaneFit p;
  p.normal = Eigen::Vector3d::UnitZ();
  p.centroid = Eigen::Vector3d(1, 2, 3);
  p.d = -3.0;
  p.axis1 = Eigen::Vector3d::UnitX();
  p.axis2 = Eigen::Vector3d::UnitY();
  p.spread1 = 0.25;
  p.spread2 = 0.04;
  p.rms = 0.005;
  p.points = 400;
  const PlaneFit up = PerturbPlane(p, 0, 2.0);
  EXPECT_NEAR(up.Distance(p.centroid), -2.0 * 0.005 / 20.0, 1e-15);
  const PlaneFit tilt = PerturbPlane(p, 1, 1.0);
  EXPECT_NEAR(std::atan2(tilt.normal.x(), tilt.normal.z()), 0.005 / std::sqrt(400 * 0.25), 1e-12);
  EXPECT_NEAR(tilt.Distance(p.centroid), 0.0, 1e-12);  // tilts about the centroid
  // A distance between two parallel planes: the two offsets' sigmas add.
  PlaneFit q = p;
  q.centroid.z() = 4.0;
  q.d = -4.0;
  const std::vector<PlaneFit> planes = {p, q};
  const double sigma = PropagateSigma(planes, [](std::span<const PlaneFit> s) { return s[1].Distance(s[0].centroid); });
  EXPECT_NEAR(sigma, std::sqrt(2.0) * 0.005 / 20.0, 1e-9);
}

// The propagated sigma of a box's edge lengths against their spread over
// independent noise draws.
TEST(Uncertainty, PredictedEdgeSigmaMatchesTheSpreadOverNoiseDraws) {
  const Eigen::Vector3d size(2.0, 1.5, 1.0);
  constexpr int kDraws = 12;
  std::map<std::string, std::vector<double>> lengths;
  std::map<std::string, double> predicted;
  for (int draw = 0; draw < kDraws; ++draw) {
    auto m = MeasureComponentCloud(
        measurement_testing::SampleBox(size, {true, true, true, true, true, true}, 0.025, 0.005, 100 + draw),
        std::nullopt, {});
    ASSERT_TRUE(m.ok()) << m.error().ToString();
    ASSERT_EQ(m->tree.edges().size(), 12u);
    // Edges keyed by where they are (plane numbers may swap between draws).
    for (const auto& d : m->dimensions) {
      if (d.kind != DimensionKind::kEdgeLength) continue;
      const EdgeNode* e = nullptr;
      for (const auto& edge : m->tree.edges()) e = edge.line == *d.line ? &edge : e;
      const Eigen::Vector3d mid = m->tree.Global(0.5 * (e->start + e->end));
      const std::string key = std::to_string(std::lround(4 * mid.x())) + "," + std::to_string(std::lround(4 * mid.y())) +
                              "," + std::to_string(std::lround(4 * mid.z()));
      lengths[key].push_back(d.value);
      predicted[key] += d.uncertainty / kDraws;
    }
  }
  double ratio_sum = 0.0;
  int edges = 0;
  for (const auto& [name, values] : lengths) {
    if (values.size() != kDraws) continue;
    double mean = 0.0, var = 0.0;
    for (double v : values) mean += v / kDraws;
    for (double v : values) var += (v - mean) * (v - mean) / (kDraws - 1);
    ratio_sum += std::sqrt(var) / predicted[name];
    ++edges;
  }
  ASSERT_EQ(edges, 12);
  // Within a factor 1.6 on average (12 draws estimate a sigma to about 20 %).
  const double ratio = ratio_sum / edges;
  EXPECT_GT(ratio, 1.0 / 1.6);
  EXPECT_LT(ratio, 1.6);
  RecordProperty("measured_over_predicted_sigma", std::to_string(ratio));
}

}  // namespace
}  // namespace asbuilt
