#include "core/measurement/component_measurement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/measurement/measurement_test_scenes.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;
using measurement_testing::FaceOfPlane;
using measurement_testing::SampleBentCap;
using measurement_testing::SampledCap;

const SampledCap& PaperCap() {
  static const SampledCap cap = [] {
    synth::BentCapSceneOptions options;
    options.origin = Vector3d(500000.0, 4000000.0, 12.0);  // georeferenced
    return SampleBentCap(options, 1500.0, 3);
  }();
  return cap;
}

Vector3d GroundSeed(const SampledCap& s) {
  return Vector3d(s.cap->bounds.min.x() - 1.5, s.cap->bounds.min.y() + 1.0, s.truth.origin.z());
}
Vector3d TopSeed(const SampledCap& s) {
  return Vector3d(s.cap->bounds.center().x(), s.cap->bounds.center().y(), s.cap->bounds.max.z());
}

const ComponentMeasurement& Measured() {
  static const ComponentMeasurement m = [] {
    auto r = MeasureComponent(PaperCap().cloud, GroundSeed(PaperCap()), TopSeed(PaperCap()), {});
    EXPECT_TRUE(r.ok()) << r.error().ToString();
    return r.ok() ? std::move(*r) : ComponentMeasurement{};
  }();
  return m;
}

TEST(ComponentMeasurement, PaperBentCapHasTheVisibleTopology) {
  const SampledCap& s = PaperCap();
  const auto& tree = Measured().tree;
  // Truth: 9 visible faces (2 ends, 7 sides; the bottom rests on the ground),
  // 20 edges between them (16 closed, 4 open down to the unseen bottom),
  // 12 corners of three visible faces.
  ASSERT_EQ(s.visible.faces.size(), 9u);
  EXPECT_EQ(tree.planes().size(), s.visible.faces.size());
  EXPECT_EQ(tree.lines().size(), s.visible.closed_edges.size() + s.visible.open_edges.size());
  EXPECT_EQ(tree.corners().size(), s.visible.corners.size());
  size_t closed = 0, open = 0;
  for (const auto& e : tree.edges()) (e.open() ? open : closed)++;
  EXPECT_EQ(closed, s.visible.closed_edges.size());
  EXPECT_EQ(open, s.visible.open_edges.size());
  EXPECT_TRUE(tree.partial());  // the open edges
  const auto faces = FaceOfPlane(*s.cap, tree);
  EXPECT_EQ(faces.size(), tree.planes().size()) << "every plane is a truth face";
}

TEST(ComponentMeasurement, PaperBentCapEdgeLengthsWithin3mmMae) {
  const SampledCap& s = PaperCap();
  const auto& tree = Measured().tree;
  const auto faces = FaceOfPlane(*s.cap, tree);
  double abs_sum = 0.0, worst = 0.0;
  int matched = 0, reentrant = 0;
  for (const auto& e : tree.edges()) {
    if (e.open()) continue;
    const int fa = faces.at(e.line.i), fb = faces.at(e.line.j);
    for (const auto& t : s.visible.closed_edges) {
      if (!((t.faces[0] == fa && t.faces[1] == fb) || (t.faces[0] == fb && t.faces[1] == fa))) continue;
      const double error = std::abs(e.length() - (t.end - t.start).norm());
      abs_sum += error;
      worst = std::max(worst, error);
      ++matched;
      const LineNode* line = tree.FindLine(e.line);
      EXPECT_EQ(line->reentrant, t.reentrant) << ToString(e.line);
      reentrant += line->reentrant;
      // Corners where the truth has them.
      const Vector3d a = tree.Global(e.start), b = tree.Global(e.end);
      EXPECT_LT(std::min((a - t.start).norm() + (b - t.end).norm(), (a - t.end).norm() + (b - t.start).norm()), 0.02);
    }
  }
  EXPECT_EQ(matched, static_cast<int>(s.visible.closed_edges.size()));
  EXPECT_EQ(reentrant, 2);  // where the ledges meet the stem
  ASSERT_GT(matched, 0);
  EXPECT_LE(abs_sum / matched, 0.003) << "worst " << worst;
  RecordProperty("edge_mae_mm", std::to_string(1000.0 * abs_sum / matched));
}

TEST(ComponentMeasurement, SameInputSameResultAndAnySeedOnTheCap) {
  const SampledCap& s = PaperCap();
  // Any point of the cap cloud works as a click; take one on the far end.
  Vector3d end_click = Vector3d::Zero();
  for (size_t i = s.cloud.size(); i-- > 0;) {
    if (s.cloud.object_ids()[i] == 1 && s.cloud.GlobalPosition(i).z() - s.truth.origin.z() > 0.3) {
      end_click = s.cloud.GlobalPosition(i);
      break;
    }
  }
  for (const Vector3d& click : {TopSeed(s), end_click}) {
    auto again = MeasureComponent(s.cloud, GroundSeed(s), click, {});
    ASSERT_TRUE(again.ok()) << again.error().ToString();
    ASSERT_EQ(again->dimensions.size(), Measured().dimensions.size());
    for (size_t d = 0; d < again->dimensions.size(); ++d) {
      EXPECT_EQ(again->dimensions[d].name, Measured().dimensions[d].name);
      EXPECT_EQ(again->dimensions[d].value, Measured().dimensions[d].value);
    }
  }
}

}  // namespace
}  // namespace asbuilt
