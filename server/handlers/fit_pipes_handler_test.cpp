// The fit_pipes job on a scanned pipe rack with ground truth: picks on each
// pipe give its radius, nominal size and axis; a pick on the wall is
// refused; the artifacts are written and read back; a second job on the
// same dataset reuses the cached preparation.
#include "server/handlers/fit_pipes_handler.h"

#include <gtest/gtest.h>

#include <numbers>

#include <nlohmann/json.hpp>

#include "core/cad/step_reader.h"
#include "core/fitting/cylinder.h"
#include "core/fitting/fitting_test_scenes.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/tls_scanner.h"
#include "server/handlers/handler_test_fixture.h"

namespace asbuilt::handlers {
namespace {

using nlohmann::json;

struct RackScan {
  PointCloud cloud;
  synth::SceneTruth truth;
};

const RackScan& Rack() {
  static const RackScan scan = [] {
    synth::PipeRackOptions options;
    options.origin = Eigen::Vector3d(500000.0, 4000000.0, 100.0);
    options.length_m = 8.0;
    options.pipes = 4;
    options.clutter = 0;
    auto scene = synth::BuildPipeRack(options, 11);
    EXPECT_TRUE(scene.ok());
    synth::TlsOptions tls;
    tls.stations = scene->default_stations();
    tls.horizontal_step_deg = 0.12;
    tls.vertical_step_deg = 0.12;
    tls.range_noise_sigma_m = 0.002;
    auto scanned = synth::ScanTls(*scene, tls, 5);
    EXPECT_TRUE(scanned.ok());
    return RackScan{std::move(scanned->cloud), synth::TruthFor(*scene, *scanned)};
  }();
  return scan;
}

// The cloud point of an object nearest to a global position.
std::optional<Eigen::Vector3d> PointOn(const PointCloud& cloud, int32_t object, const Eigen::Vector3d& near) {
  std::optional<Eigen::Vector3d> best;
  double best_d = 1e300;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.object_ids()[i] != object) continue;
    const Eigen::Vector3d p = cloud.GlobalPosition(i);
    const double d = (p - near).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = p;
    }
  }
  return best;
}

void AddPick(v1::SeedGroup* group, const Eigen::Vector3d& p) {
  auto* point = group->add_points();
  point->set_x(p.x());
  point->set_y(p.y());
  point->set_z(p.z());
}

class FitPipesHandlerTest : public testing::HandlerTest {
 protected:
  // Runs the job to success and parses its report.json.
  void RunAndReadReport(const v1::SubmitJobRequest& request, std::string* job, json* report) {
    *job = QueueJob(request, "", "fit_pipes");
    FitPipesHandler handler;
    const Status st = RunJob(handler, *job);
    ASSERT_TRUE(st.ok()) << st.error().ToString();
    auto artifact = Artifact(*job, "report.json");
    ASSERT_TRUE(artifact.has_value());
    *report = json::parse(BlobBytes(artifact->sha256));
    EXPECT_EQ(report->at("units"), "m");
  }

  // A second job on the same dataset (its first seed group only) reuses the
  // preparation the first one cached.
  void ExpectSecondJobReusesThePreparation(const v1::SubmitJobRequest& request) {
    v1::SubmitJobRequest again = request;
    again.mutable_seeds()->DeleteSubrange(1, again.seeds_size() - 1);
    const std::string second = QueueJob(again, "", "fit_pipes");
    FitPipesHandler handler;
    ASSERT_TRUE(RunJob(handler, second).ok());
    EXPECT_TRUE(HasMessage(second, "preparation reused"));
  }
};

// Two pipes in the open (seen from one side, 1 mm noise, 5 % outliers) and a
// wall, at a georeferenced origin: the job's whole path, from picks to the
// four artifacts and the cached preparation.
TEST_F(FitPipesHandlerTest, PicksOnOpenPipesGiveTheirSizesAndArtifactsAndTheWallIsRefused) {
  namespace ft = asbuilt::fitting_testing;
  ft::SampleSpec spec;
  spec.spacing = 0.005;
  spec.noise = 0.001;
  spec.outliers = 0.05;
  const double pi = std::numbers::pi;
  struct Truth {
    std::string id;
    Eigen::Vector3d point, dir;
    double r;
    std::string nominal;
  };
  const std::vector<Truth> truths = {
      {"P6", {0.0, 0.0, 1.0}, Eigen::Vector3d::UnitX(), 0.168275 / 2, "NPS 6"},
      {"P4", {2.0, 1.0, 1.3}, Eigen::Vector3d::UnitY(), 0.1143 / 2, "NPS 4"},
  };
  std::vector<Eigen::Vector3f> pts;
  for (const auto& t : truths) {
    spec.seed += 1;
    auto c = ft::CylinderPoints(t.point, t.dir, t.r, 2.0, -0.45 * pi, 0.45 * pi, spec);
    pts.insert(pts.end(), c.begin(), c.end());
  }
  auto wall = ft::PlanePoints({1.0, -1.5, 1.0}, Eigen::Vector3d::UnitY(), 1.0, spec);
  pts.insert(pts.end(), wall.begin(), wall.end());
  PointCloud cloud = ft::ToCloud(pts);
  cloud.SetOrigin(Eigen::Vector3d(500000.0, 4000000.0, 100.0));
  cloud.positions() = pts;  // local offsets from the georeferenced origin
  const std::string dataset = AddCloudDataset(cloud, "open pipes", "open.ply");

  v1::SubmitJobRequest request;
  request.set_type(v1::JOB_TYPE_FIT_PIPES);
  request.add_inputs()->set_dataset_id(dataset);
  for (const auto& t : truths) {
    v1::SeedGroup* group = request.add_seeds();
    group->set_object_id(t.id);
    for (double along : {-0.4, 0.3}) {
      const Eigen::Vector3d target = cloud.origin() + t.point + along * t.dir + t.r * t.dir.unitOrthogonal();
      AddPick(group, target);
    }
  }
  v1::SeedGroup* on_wall = request.add_seeds();
  on_wall->set_object_id("WALL");
  AddPick(on_wall, cloud.origin() + Eigen::Vector3d(1.2, -1.5, 1.1));
  std::string job;
  json report;
  ASSERT_NO_FATAL_FAILURE(RunAndReadReport(request, &job, &report));
  ASSERT_EQ(report.at("pipes").size(), 3u);
  for (size_t i = 0; i < truths.size(); ++i) {
    const json& pipe = report.at("pipes")[i];
    const Truth& t = truths[i];
    ASSERT_EQ(pipe.at("id"), t.id);
    ASSERT_EQ(pipe.at("verdict"), "pipe") << pipe.dump();
    EXPECT_NEAR(pipe.at("radius").get<double>(), t.r, 0.001) << t.id;
    ASSERT_FALSE(pipe.at("nominal").is_null()) << pipe.dump();
    EXPECT_EQ(pipe.at("nominal").at("size"), t.nominal);
    const Eigen::Vector3d dir(pipe.at("direction")[0], pipe.at("direction")[1], pipe.at("direction")[2]);
    EXPECT_LT(AxisAngleDeg(dir, t.dir), 0.2) << t.id;
    // The trimmed length is the sampled 2 m, in georeferenced coordinates.
    EXPECT_NEAR(pipe.at("length").get<double>(), 2.0, 0.05) << t.id;
    const Eigen::Vector3d start(pipe.at("start")[0], pipe.at("start")[1], pipe.at("start")[2]);
    const Eigen::Vector3d axis_point = cloud.origin() + t.point;
    const Eigen::Vector3d off = (start - axis_point) - (start - axis_point).dot(t.dir) * t.dir;
    EXPECT_LT(off.norm(), 0.003) << t.id << ": start is off the true axis";
  }
  EXPECT_NE(report.at("pipes")[2].at("verdict"), "pipe");
  EXPECT_TRUE(report.at("pipes")[2].at("radius").is_null());

  for (const char* name : {"pipes.step", "pipes.ifc", "inliers.ply"}) {
    EXPECT_TRUE(Artifact(job, name).has_value()) << name;
  }
  auto step_path = blobs_->Path(Artifact(job, "pipes.step")->sha256);
  ASSERT_TRUE(step_path.ok());
  auto contents = cad::ReadStep(step_path->string());
  ASSERT_TRUE(contents.ok()) << contents.error().ToString();
  EXPECT_EQ(contents->shapes.size(), 2u);
  const std::string ifc = BlobBytes(Artifact(job, "pipes.ifc")->sha256);
  EXPECT_EQ(ifc.find("ISO-10303-21"), 0u);
  size_t segments = 0;
  for (size_t at = ifc.find("IFCPIPESEGMENT("); at != std::string::npos; at = ifc.find("IFCPIPESEGMENT(", at + 1)) {
    ++segments;
  }
  EXPECT_EQ(segments, 2u);
  EXPECT_TRUE(HasMessage(job, "prepared"));
  ExpectSecondJobReusesThePreparation(request);
}

// Where a user clicks on a pipe: at `fraction` of its length, on the part
// the scanner saw best (the pipe's point nearest the station within 2 cm of
// that cross-section), in the dataset's own coordinates.
std::optional<Eigen::Vector3d> ClickOn(const PointCloud& cloud, const synth::ObjectTruth& object,
                                       const Eigen::Vector3d& station, double fraction) {
  const auto& c = *object.cylinder;
  std::optional<Eigen::Vector3d> best;
  double best_d = 1e300;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.object_ids()[i] != object.id) continue;
    const Eigen::Vector3d p = cloud.GlobalPosition(i);
    if (std::abs((p - c.axis_point).dot(c.direction) - fraction * c.length) > 0.02) continue;
    const double d = (p - station).squaredNorm();
    if (d < best_d) best_d = d, best = p;
  }
  return best;
}

TEST_F(FitPipesHandlerTest, PicksOnARackGiveEachPipeItsSizeAndAxisAndTheWallIsRefused) {
  const RackScan& rack = Rack();
  const std::string dataset = AddCloudDataset(rack.cloud, "rack", "rack.ply");
  v1::SubmitJobRequest request;
  request.set_type(v1::JOB_TYPE_FIT_PIPES);
  request.add_inputs()->set_dataset_id(dataset);
  std::map<std::string, const synth::ObjectTruth*> expected;
  for (const auto& object : rack.truth.objects) {
    if (object.type != synth::ObjectType::kPipe || !object.cylinder || object.cylinder->length < 2.0) continue;
    v1::SeedGroup* group = request.add_seeds();
    std::string id = "P";  // appended, not "P" + ...: GCC 12 -O3 false -Wrestrict (bug 105329)
    id += std::to_string(object.id);
    group->set_object_id(id);
    group->set_role(v1::SEED_ROLE_OBJECT);
    const Eigen::Vector3d station = rack.truth.acquisition->positions.front();
    for (double f : {0.35, 0.65}) {
      if (auto p = ClickOn(rack.cloud, object, station, f)) AddPick(group, *p);
    }
    if (group->points_size() == 0) request.mutable_seeds()->RemoveLast();
    else expected[group->object_id()] = &object;
  }
  ASSERT_GE(expected.size(), 3u);
  for (const auto& object : rack.truth.objects) {
    if (object.type != synth::ObjectType::kWall) continue;
    auto p = PointOn(rack.cloud, object.id, object.bounds.center());
    ASSERT_TRUE(p.has_value());
    v1::SeedGroup* group = request.add_seeds();
    group->set_object_id("WALL");
    AddPick(group, *p);
    break;
  }
  std::string job;
  json report;
  ASSERT_NO_FATAL_FAILURE(RunAndReadReport(request, &job, &report));
  int confident = 0, nominal_right = 0;
  for (const auto& pipe : report.at("pipes")) {
    const std::string id = pipe.at("id");
    if (id == "WALL") {
      EXPECT_NE(pipe.at("verdict"), "pipe") << pipe.dump();
      continue;
    }
    const synth::ObjectTruth& truth = *expected.at(id);
    EXPECT_EQ(pipe.at("verdict"), "pipe") << pipe.dump();
    if (pipe.at("verdict") != "pipe") continue;
    ++confident;
    const double radius = pipe.at("radius");
    // Measured: 6 of 7 within 1 mm; an NPS 8 seen only on its underside
    // between beams is 2.6 mm small and stays unsnapped (OD 5.2 mm off).
    EXPECT_NEAR(radius, truth.cylinder->radius, 0.003) << id;
    if (!pipe.at("nominal").is_null() && pipe.at("nominal").at("size") == truth.cylinder->nominal) ++nominal_right;
    const Eigen::Vector3d dir(pipe.at("direction")[0], pipe.at("direction")[1], pipe.at("direction")[2]);
    EXPECT_LT(AxisAngleDeg(dir, truth.cylinder->direction), 0.5) << id;
    // Georeferenced end points, in the dataset's coordinates.
    const Eigen::Vector3d start(pipe.at("start")[0], pipe.at("start")[1], pipe.at("start")[2]);
    EXPECT_GT(start.x(), 499000.0);
    EXPECT_GT(start.y(), 3999000.0);
  }
  EXPECT_EQ(confident, static_cast<int>(expected.size()));
  EXPECT_GE(nominal_right, confident - 1);

  for (const char* name : {"pipes.step", "pipes.ifc", "inliers.ply"}) {
    EXPECT_TRUE(Artifact(job, name).has_value()) << name;
  }
  const auto step = Artifact(job, "pipes.step");
  ASSERT_TRUE(step.has_value());
  auto path = blobs_->Path(step->sha256);
  ASSERT_TRUE(path.ok());
  auto contents = cad::ReadStep(path->string());
  ASSERT_TRUE(contents.ok()) << contents.error().ToString();
  EXPECT_GE(contents->shapes.size(), expected.size());
  EXPECT_TRUE(HasMessage(job, "prepared"));
  ExpectSecondJobReusesThePreparation(request);
}

// Automatic mode on the rack: every straight pipe found once (no second
// cylinder of another radius on it), each with its size, none on the wall
// or the floor, and the same artifacts as for picks.
TEST_F(FitPipesHandlerTest, AutomaticModeFindsEveryRackPipeOnceAndNothingOnTheWall) {
  const RackScan& rack = Rack();
  const std::string dataset = AddCloudDataset(rack.cloud, "rack", "rack.ply");
  v1::SubmitJobRequest request;
  request.set_type(v1::JOB_TYPE_FIT_PIPES);
  request.add_inputs()->set_dataset_id(dataset);
  std::string job;
  json report;
  ASSERT_NO_FATAL_FAILURE(RunAndReadReport(request, &job, &report));
  std::map<int32_t, int> found;  // truth pipe id -> detections on its axis
  int elsewhere = 0;
  for (const auto& pipe : report.at("pipes")) {
    if (pipe.at("radius").is_null()) continue;
    const Eigen::Vector3d start(pipe.at("start")[0], pipe.at("start")[1], pipe.at("start")[2]);
    const Eigen::Vector3d end(pipe.at("end")[0], pipe.at("end")[1], pipe.at("end")[2]);
    const Eigen::Vector3d dir(pipe.at("direction")[0], pipe.at("direction")[1], pipe.at("direction")[2]);
    const double radius = pipe.at("radius");
    // Every truth pipe on this axis it covers half of (a run joined by a
    // flange is two truth objects on one axis, and one detection may span both).
    const synth::ObjectTruth* on = nullptr;
    for (const auto& object : rack.truth.objects) {
      if (object.type != synth::ObjectType::kPipe || !object.cylinder) continue;
      const auto& c = *object.cylinder;
      const Cylinder truth{c.axis_point, c.direction, c.radius};
      if (AxisAngleDeg(dir, c.direction) > 2.0 || DistanceToAxis(truth, start) > 0.02 ||
          std::abs(radius - c.radius) > 0.005)
        continue;
      const double a = AxisParameter(truth, start), b = AxisParameter(truth, end);
      const double overlap = std::min(std::max(a, b), c.length) - std::max(std::min(a, b), 0.0);
      if (overlap < 0.5 * c.length) continue;
      on = &object;
      ++found[object.id];
    }
    if (on == nullptr) {
      ++elsewhere;
      ADD_FAILURE() << "a cylinder on no straight pipe: " << pipe.dump();
      continue;
    }
    EXPECT_NEAR(radius, on->cylinder->radius, 0.003) << pipe.dump();
  }
  int long_pipes = 0;
  for (const auto& object : rack.truth.objects) {
    if (object.type != synth::ObjectType::kPipe || !object.cylinder || object.cylinder->length < 2.0) continue;
    ++long_pipes;
    EXPECT_EQ(found[object.id], 1) << object.name;
  }
  EXPECT_GE(long_pipes, 3);
  EXPECT_EQ(elsewhere, 0);
  EXPECT_TRUE(HasMessage(job, "automatic mode"));
  EXPECT_TRUE(Artifact(job, "pipes.step").has_value());
  EXPECT_TRUE(Artifact(job, "pipes.ifc").has_value());
}

TEST_F(FitPipesHandlerTest, AutomaticModeOnAPlaneFindsNoPipe) {
  PointCloud cloud = asbuilt::fitting_testing::ToCloud(
      asbuilt::fitting_testing::PlanePoints({0, 0, 0}, Eigen::Vector3d::UnitZ(), 0.5, {}));
  const std::string dataset = AddCloudDataset(cloud, "plane", "plane.ply");
  v1::SubmitJobRequest request;
  request.set_type(v1::JOB_TYPE_FIT_PIPES);
  request.add_inputs()->set_dataset_id(dataset);
  std::string job;
  json report;
  ASSERT_NO_FATAL_FAILURE(RunAndReadReport(request, &job, &report));
  EXPECT_TRUE(report.at("pipes").empty()) << report.dump();
  EXPECT_FALSE(Artifact(job, "pipes.step").has_value());
}

}  // namespace
}  // namespace asbuilt::handlers
