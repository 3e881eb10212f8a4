// Issue 4's acceptance: the same seed picks on the same georeferenced scan,
// sent through native gRPC, through REST/JSON and through `asbuilt run`
// (no server), give the same report.json: the same verdicts, cylinders,
// sizes and end points to the last digit. Against the real asbuiltd and the
// real asbuilt binary.
// Eigen (through running_server.h) before httplib.h, whose system headers
// define macros that break Eigen's templates when they come first.
#include "tests/server/running_server.h"
#include "core/fitting/fitting_test_scenes.h"
#include "core/io/cloud_io.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include "tests/server/rest_job.h"  // after the Eigen headers, as httplib.h

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

using nlohmann::json;
using fitting_testing::CylinderPoints;
using fitting_testing::PlanePoints;
using fitting_testing::SampleSpec;

const Eigen::Vector3d kOrigin(500000.0, 4000000.0, 100.0);

struct Pipe {
  Eigen::Vector3d point, direction;
  double radius;
};

// Two horizontal pipes (NPS 4 and NPS 6) seen from one side and a wall
// behind them, 1 mm noise, 2 % outliers, at a georeferenced origin.
struct Scene {
  PointCloud cloud{kOrigin};
  std::vector<Pipe> pipes;
};

Scene MakeScene() {
  Scene s;
  SampleSpec spec;
  spec.spacing = 0.006;
  spec.noise = 0.001;
  spec.outliers = 0.02;
  s.pipes = {{{0, 0, 2.0}, Eigen::Vector3d::UnitX(), 0.05715}, {{0, 0.3, 2.0}, Eigen::Vector3d::UnitX(), 0.0841}};
  auto& pts = s.cloud.positions();
  for (size_t k = 0; k < s.pipes.size(); ++k) {
    spec.seed = 10 + k;
    const auto& p = s.pipes[k];
    auto part = CylinderPoints(p.point, p.direction, p.radius, 3.0, -1.8, 1.8, spec);
    pts.insert(pts.end(), part.begin(), part.end());
  }
  spec.seed = 20;
  auto wall = PlanePoints({0, 0.7, 2.0}, Eigen::Vector3d::UnitY(), 1.0, spec);
  pts.insert(pts.end(), wall.begin(), wall.end());
  return s;
}

// A click on pipe k at axial position t (the cloud point nearest to its
// surface on the side the points cover), in global coordinates.
Eigen::Vector3d Click(const Scene& s, size_t k, double t) {
  const Pipe& p = s.pipes[k];
  const Eigen::Vector3d x = p.direction.unitOrthogonal();
  const Eigen::Vector3d target = p.point + t * p.direction + p.radius * x;
  double best = 1e300;
  Eigen::Vector3d click = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < s.cloud.size(); ++i) {
    const double d = (s.cloud.positions()[i].cast<double>() - target).squaredNorm();
    if (d < best) best = d, click = s.cloud.GlobalPosition(i);
  }
  return click;
}

// The seeds as protobuf JSON (REST and the CLI's --seeds file): one group
// per pipe with two picks, one on the wall.
json SeedsJson(const Scene& s) {
  json seeds = json::array();
  auto point = [](const Eigen::Vector3d& p) { return json{{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}; };
  for (size_t k = 0; k < s.pipes.size(); ++k) {
    std::string id = "P";  // appended, not "P" + ...: GCC 12 -O3 false -Wrestrict (bug 105329)
    id += std::to_string(k + 1);
    seeds.push_back({{"objectId", id},
                     {"role", "SEED_ROLE_OBJECT"},
                     {"points", {point(Click(s, k, -0.6)), point(Click(s, k, 0.7))}}});
  }
  const Eigen::Vector3d wall = kOrigin + Eigen::Vector3d(0.2, 0.7, 2.6);
  seeds.push_back({{"objectId", "WALL"}, {"role", "SEED_ROLE_OBJECT"}, {"points", {point(wall)}}});
  return seeds;
}

void ToProto(const json& seeds, v1::SubmitJobRequest* request) {
  for (const auto& g : seeds) {
    v1::SeedGroup* group = request->add_seeds();
    group->set_object_id(g.at("objectId").get<std::string>());
    group->set_role(v1::SEED_ROLE_OBJECT);
    for (const auto& p : g.at("points")) {
      auto* point = group->add_points();
      point->set_x(p.at("x"));
      point->set_y(p.at("y"));
      point->set_z(p.at("z"));
    }
  }
}

class FitPipesEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = MakeScene();
    ply_ = dir_.File("pipes.ply");
    ASSERT_TRUE(io::WritePointCloud(ply_, scene_.cloud).ok());
    seeds_ = SeedsJson(scene_);
    ASSERT_TRUE(server_.Start());
  }

  std::string Upload() {
    v1::UploadStatus status;
    const grpc::Status st = StreamUpload(*server_.datasets, ReadWholeFile(ply_), "pipes.ply", &status);
    EXPECT_TRUE(st.ok()) << st.error_message();
    EXPECT_TRUE(status.complete());
    return status.dataset().id();
  }

  json ViaGrpc(const std::string& dataset) {
    v1::SubmitJobRequest submit;
    submit.set_type(v1::JOB_TYPE_FIT_PIPES);
    submit.add_inputs()->set_dataset_id(dataset);
    ToProto(seeds_, &submit);
    const v1::Job done = SubmitAndWait(*server_.jobs, submit);
    const std::string data = DownloadArtifactBytes(*server_.artifacts, done.id(), "report.json");
    return data.empty() ? json{} : json::parse(data);
  }

  json ViaRest(const std::string& dataset) {
    const json submit = {{"type", "JOB_TYPE_FIT_PIPES"}, {"inputs", {{{"datasetId", dataset}}}}, {"seeds", seeds_}};
    return SubmitOverRestAndGetReport(server_.http_port(), submit);
  }

  json ViaCli() {
    const std::string seeds_file = dir_.File("seeds.json");
    WriteFile(seeds_file, seeds_.dump(2));
    const std::string out = dir_.File("cli-out");
    DaemonProcess cli(ASBUILT_CLI_PATH, {"run", "fit_pipes", "--in", ply_, "--seeds", seeds_file, "--out", out},
                      dir_.File("cli.stderr"));
    EXPECT_TRUE(cli.started()) << cli.start_error();
    const auto code = cli.Wait(std::chrono::minutes(5));
    EXPECT_EQ(code, 0) << cli.Stderr();
    return json::parse(ReadWholeFile(out + "/report.json"));
  }

  TempDir dir_;
  RunningServer server_{dir_.File("data"), dir_.File("asbuiltd.log")};
  Scene scene_;
  std::string ply_;
  json seeds_;
};

TEST_F(FitPipesEndToEnd, TheSameSeedsThroughGrpcRestAndRunGiveTheSameReport) {
  const std::string dataset = Upload();
  ASSERT_FALSE(dataset.empty());
  const json grpc_report = ViaGrpc(dataset);
  const json rest_report = ViaRest(dataset);
  const json cli_report = ViaCli();
  ASSERT_TRUE(grpc_report.contains("pipes")) << grpc_report.dump();
  // The fit itself: both pipes confident with their sizes, the wall refused.
  const json& pipes = grpc_report.at("pipes");
  ASSERT_EQ(pipes.size(), 3u);
  EXPECT_EQ(pipes[0].at("verdict"), "pipe") << pipes[0].dump();
  EXPECT_EQ(pipes[0].at("nominal").at("size"), "NPS 4");
  EXPECT_EQ(pipes[1].at("verdict"), "pipe") << pipes[1].dump();
  EXPECT_EQ(pipes[1].at("nominal").at("size"), "NPS 6");
  EXPECT_NE(pipes[2].at("verdict"), "pipe");
  // Georeferenced end points, in the dataset's coordinates.
  EXPECT_NEAR(pipes[0].at("start")[0].get<double>(), 500000.0, 2.0);
  EXPECT_NEAR(pipes[0].at("start")[2].get<double>(), 102.0, 0.01);
  // The same report every way in: only the preparation cache and the input's
  // name may differ (the REST job reuses the gRPC job's preparation).
  EXPECT_EQ(rest_report.at("pipes"), grpc_report.at("pipes"));
  EXPECT_EQ(cli_report.at("pipes"), grpc_report.at("pipes"));
  EXPECT_EQ(cli_report.at("units"), grpc_report.at("units"));
  EXPECT_EQ(cli_report.at("input").at("sha256"), grpc_report.at("input").at("sha256"));
  EXPECT_EQ(rest_report.at("preparation").at("cached"), true);
}

}  // namespace
}  // namespace asbuilt::testing
