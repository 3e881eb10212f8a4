// The precast yard's components (core/synth/precast_yard_scene.h: girders,
// an inverted-T cap, a hammerhead cap with seat notches), each clicked in
// one UAV cloud of the whole yard: the visible topology and the closed
// edges' lengths, and edge accuracy over noise levels on the paper-like cap.
#include <gtest/gtest.h>

#include "core/measurement/component_measurement.h"
#include "core/measurement/measurement_test_scenes.h"
#include "core/synth/precast_yard_scene.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;

struct EdgeErrors {
  double mae = 0.0, worst = 0.0;
  int matched = 0;
};

// Closed edges of the tree against the truth's closed edges with the same faces.
EdgeErrors CompareEdges(const MeasurementTree& tree, const synth::ObjectTruth& object,
                        const synth::VisibleTopology& visible) {
  const auto faces = measurement_testing::FaceOfPlane(object, tree);
  EdgeErrors out;
  double sum = 0.0;
  for (const auto& e : tree.edges()) {
    if (e.open() || !faces.count(e.line.i) || !faces.count(e.line.j)) continue;
    const int fa = faces.at(e.line.i), fb = faces.at(e.line.j);
    for (const auto& t : visible.closed_edges) {
      if ((t.faces[0] == fa && t.faces[1] == fb) || (t.faces[0] == fb && t.faces[1] == fa)) {
        const double err = std::abs(e.length() - (t.end - t.start).norm());
        sum += err;
        out.worst = std::max(out.worst, err);
        ++out.matched;
      }
    }
  }
  out.mae = out.matched ? sum / out.matched : 0.0;
  return out;
}

// Faces narrower than about two neighbourhood radii (k = 50) have no
// points with clean normals, so region growing cannot find them: the
// hammerhead's seat walls (0.25-0.35 m) and the girders' ends need a cloud
// denser than the paper cap's (5000 points/m^2, 1.4 cm spacing, radius 5 cm).
TEST(YardComponents, EveryComponentOfTheYardHasItsVisibleTopology) {
  synth::PrecastYardOptions options;
  options.origin = Vector3d(500000.0, 4000000.0, 8.0);
  auto scene = synth::BuildPrecastYard(options, 21);
  ASSERT_TRUE(scene.ok());
  synth::UavOptions uav;
  uav.density_per_m2 = 5000.0;
  uav.noise_sigma_m = 0.005;
  uav.colors = false;
  uav.part_ids = true;
  auto scan = synth::SampleUav(*scene, uav, 21);
  ASSERT_TRUE(scan.ok());
  const synth::SceneTruth truth = synth::TruthFor(*scene, *scan);
  int measured = 0;
  for (const auto& object : truth.objects) {
    if (object.type != synth::ObjectType::kBentCap && object.type != synth::ObjectType::kPrecastBeam) continue;
    const auto visible = synth::VisibleTopologyOf(object, synth::FacePointCounts(scan->cloud, object.id), 500);
    const Vector3d ground(object.bounds.center().x(), object.bounds.min.y() - 1.2, truth.origin.z());
    // The component seed: a point of the object's top.
    Vector3d click = object.bounds.center();
    double best = -1e9;
    for (size_t i = 0; i < scan->cloud.size(); i += 7) {
      if (scan->cloud.object_ids()[i] != object.id) continue;
      const Vector3d p = scan->cloud.GlobalPosition(i);
      if (p.z() > best) best = p.z(), click = p;
    }
    auto m = MeasureComponent(scan->cloud, ground, click, {});
    ASSERT_TRUE(m.ok()) << object.name << ": " << m.error().ToString();
    EXPECT_EQ(m->tree.planes().size(), visible.faces.size()) << object.name;
    EXPECT_EQ(m->tree.corners().size(), visible.corners.size()) << object.name;
    size_t closed = 0;
    for (const auto& e : m->tree.edges()) closed += !e.open();
    EXPECT_EQ(closed, visible.closed_edges.size()) << object.name;
    const EdgeErrors err = CompareEdges(m->tree, object, visible);
    EXPECT_EQ(err.matched, static_cast<int>(visible.closed_edges.size())) << object.name;
    EXPECT_LE(err.mae, 0.003) << object.name << " worst " << err.worst;
    RecordProperty(object.name + " edge_mae_mm", std::to_string(1000.0 * err.mae));
    ++measured;
  }
  EXPECT_EQ(measured, 4);
}

TEST(YardComponents, PaperCapEdgeErrorGrowsWithNoiseButStaysWithinBounds) {
  // Noise sigma -> allowed MAE (the acceptance is 3 mm at 5 mm).
  const std::pair<double, double> levels[] = {{0.002, 0.002}, {0.005, 0.003}, {0.010, 0.006}};
  for (const auto& [noise, bound] : levels) {
    synth::BentCapSceneOptions options;
    options.length_m = 10.0;
    options.girder = false;
    auto scene = synth::BuildBentCapScene(options, 5);
    ASSERT_TRUE(scene.ok());
    synth::UavOptions uav;
    uav.density_per_m2 = 1500.0;
    uav.noise_sigma_m = noise;
    uav.colors = false;
    uav.part_ids = true;
    auto scan = synth::SampleUav(*scene, uav, 5);
    ASSERT_TRUE(scan.ok());
    const synth::SceneTruth truth = synth::TruthFor(*scene, *scan);
    const auto& cap = *truth.Object(1);
    const auto visible = synth::VisibleTopologyOf(cap, synth::FacePointCounts(scan->cloud, 1), 500);
    auto m = MeasureComponent(scan->cloud, Vector3d(cap.bounds.min.x() - 1.5, cap.bounds.min.y() + 1.0, 0.0),
                              Vector3d(cap.bounds.center().x(), cap.bounds.center().y(), cap.bounds.max.z()), {});
    ASSERT_TRUE(m.ok()) << noise << ": " << m.error().ToString();
    const EdgeErrors err = CompareEdges(m->tree, cap, visible);
    EXPECT_EQ(err.matched, static_cast<int>(visible.closed_edges.size())) << noise;
    EXPECT_LE(err.mae, bound) << "noise " << noise << " worst " << err.worst;
    RecordProperty("noise_" + std::to_string(static_cast<int>(noise * 1000)) + "mm_edge_mae_mm",
                   std::to_string(1000.0 * err.mae));
    RecordProperty("noise_" + std::to_string(static_cast<int>(noise * 1000)) + "mm_edge_max_mm",
                   std::to_string(1000.0 * err.worst));
  }
}

}  // namespace
}  // namespace asbuilt
