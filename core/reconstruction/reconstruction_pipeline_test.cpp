#include "core/reconstruction/reconstruction_pipeline.h"

#include <gtest/gtest.h>

#include <memory>

#include "core/reconstruction/synthetic_truth_util.h"
#include "core/synth/flight_plan.h"
#include "core/synth/precast_yard_scene.h"
#include "tests/support/test_support.h"

namespace asbuilt::reconstruction {
namespace {

// One bent cap on textured ground, 14 photos of 640 x 480 on an orbit,
// RTK GPS (2 cm / 3 cm): rendered once for the binary.
struct RenderedSet {
  asbuilt::testing::TempDir dir;
  synth::Scene scene{"", 0, Eigen::Vector3d::Zero()};
  synth::UavImageSet truth;
  std::vector<std::filesystem::path> photos;
};

const RenderedSet& SmallOrbit() {
  // Destroyed at exit, which removes the folder.
  static const std::unique_ptr<RenderedSet> set = [] {
    auto s = std::make_unique<RenderedSet>();
    synth::PrecastYardOptions yard;
    yard.beams = 0;
    yard.bent_caps = 1;
    auto scene = synth::BuildPrecastYard(yard, 7);
    if (!scene.ok()) {
      ADD_FAILURE() << scene.error().ToString();
      return s;
    }
    s->scene = std::move(*scene);
    synth::UavImageSetOptions o;
    o.camera.width_px = 640;
    o.camera.height_px = 480;
    o.render.samples_per_pixel = 4;  // 1 aliases the texture: COLMAP then finds no initial pair
    synth::SubjectPlanOptions p;
    p.kind = synth::PlanKind::kOrbit;
    p.orbit_count = 14;
    auto plan = synth::PlanAroundSubject(s->scene, p, o.camera);
    if (!plan.ok()) {
      ADD_FAILURE() << plan.error().ToString();
      return s;
    }
    auto rendered = synth::RenderUavImageSet(s->scene, *plan, o, s->dir.File("set"), 7);
    if (!rendered.ok()) {
      ADD_FAILURE() << rendered.error().ToString();
      return s;
    }
    s->truth = std::move(*rendered);
    for (const auto& r : s->truth.images) s->photos.push_back(s->dir.path() / "set" / r.file);
    return s;
  }();
  return *set;
}

ReconstructionOptions SmallOptions() {
  ReconstructionOptions o;
  o.sparse.colmap.threads = 2;
  o.sparse.colmap.max_image_size = 640;
  o.sparse.prior_adjustment.threads = 2;
  o.geotags.default_horizontal_sigma_m = 0.02;
  o.geotags.default_vertical_sigma_m = 0.03;
  o.dense_options.backend = DenseBackend::kCpu;
  o.dense_options.max_image_size = 320;
  o.dense_options.source_views = 4;
  o.dense_options.patch_match.iterations = 3;
  o.dense_options.threads = 2;
  return o;
}

TEST(ReconstructionPipelineTest, RenderedOrbitIsMetricAndOnTheTrueSurfaces) {
  const RenderedSet& set = SmallOrbit();
  ASSERT_EQ(set.photos.size(), 14u);
  asbuilt::testing::TempDir work;
  auto result = ReconstructImages(set.photos, work.path() / "ws", SmallOptions());
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  const SparseResult& sparse = result->sparse;
  EXPECT_EQ(sparse.registered(), 14u);
  ASSERT_TRUE(sparse.georeferenced);
  const auto aligned = testing::CameraCentreErrors(*result, set.truth, true);
  const auto final_centres = testing::CameraCentreErrors(*result, set.truth, false);
  const auto dense = testing::DenseErrors(*result, set.scene, set.truth);
  const auto shape = testing::DenseErrors(*result, set.scene, set.truth, true);
  // Camera centres within 5 cm of the truth (GPS: 2 cm / 3 cm per axis);
  // the prior adjustment does not make them worse than the alignment alone
  // (measured: median 3.0 -> 2.4 cm, max 5.0 -> 3.5 cm).
  EXPECT_LT(final_centres.max, 0.05);
  EXPECT_LE(final_centres.median, aligned.median + 0.002);
  EXPECT_GT(sparse.scale_factor, 0.0);
  EXPECT_LT(sparse.final_rms_m, 0.06);
  // Dense points: the stereo's own error (after removing what is left of
  // the georeference, which 14 photos of RTK GPS fix to ~1 cm) within 1 cm
  // median (measured 6.7 mm), and within 2 cm median in the GPS frame
  // itself (measured 12.4 mm; the 40-photo benchmark is the acceptance run).
  EXPECT_GT(result->dense_cloud.size(), 50000u);
  EXPECT_LT(shape.median, 0.01);
  EXPECT_LT(dense.median, 0.02);
  EXPECT_EQ(result->dense_cloud.coordinate_system().crs, result->geotags.frame->CrsText());
}

}  // namespace
}  // namespace asbuilt::reconstruction
