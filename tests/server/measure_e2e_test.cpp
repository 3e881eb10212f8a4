// Issue 5's interface: the same dual seeds on the same georeferenced cloud,
// sent through native gRPC, through REST/JSON and through `asbuilt run
// measure --seeds {"ground", "component"}` (no server), give the same
// report.json: the same planes, edges, corners and dimensions to the last
// digit. Against the real asbuiltd and the real asbuilt binary.
// Eigen (through running_server.h) before httplib.h (see fit_pipes_e2e_test.cpp).
#include "tests/server/running_server.h"
#include "core/io/cloud_io.h"
#include "core/measurement/measurement_test_scenes.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include "tests/server/rest_job.h"  // after the Eigen headers, as httplib.h

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

using nlohmann::json;

const Eigen::Vector3d kOrigin(500000.0, 4000000.0, 50.0);
const Eigen::Vector3d kBoxAt(2.5, 2.4, 0.0), kBoxSize(3.0, 1.2, 0.8);

// A 3 x 1.2 x 0.8 m block standing on an 8 x 6 m patch of ground (its
// bottom unseen), 2 cm spacing, 2 mm noise, georeferenced.
PointCloud BlockOnGround() {
  PointCloud cloud = measurement_testing::SampleBox({8.0, 6.0, 0.0}, {false, false, false, false, false, true}, 0.02,
                                                    0.002, 1, kOrigin);
  const PointCloud block =
      measurement_testing::SampleBox(kBoxSize, {true, true, true, true, false, true}, 0.02, 0.002, 2, kOrigin);
  for (const auto& p : block.positions()) cloud.positions().push_back(p + kBoxAt.cast<float>());
  return cloud;
}

Eigen::Vector3d GroundSeed() { return kOrigin + Eigen::Vector3d(1.0, 1.0, 0.0); }
Eigen::Vector3d ComponentSeed() { return kOrigin + kBoxAt + Eigen::Vector3d(1.0, 0.6, kBoxSize.z()); }

json Point(const Eigen::Vector3d& p) { return json{{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}; }

class MeasureEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    ply_ = dir_.File("block.ply");
    ASSERT_TRUE(io::WritePointCloud(ply_, BlockOnGround()).ok());
    ASSERT_TRUE(server_.Start());
  }

  std::string Upload() {
    v1::UploadStatus status;
    const grpc::Status st = StreamUpload(*server_.datasets, ReadWholeFile(ply_), "block.ply", &status);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return status.dataset().id();
  }

  json ViaGrpc(const std::string& dataset) {
    v1::SubmitJobRequest submit;
    submit.set_type(v1::JOB_TYPE_MEASURE);
    submit.add_inputs()->set_dataset_id(dataset);
    for (const auto& [role, p] : {std::pair{v1::SEED_ROLE_GROUND, GroundSeed()},
                                  std::pair{v1::SEED_ROLE_COMPONENT, ComponentSeed()}}) {
      v1::SeedGroup* group = submit.add_seeds();
      group->set_role(role);
      auto* point = group->add_points();
      point->set_x(p.x());
      point->set_y(p.y());
      point->set_z(p.z());
    }
    const v1::Job done = SubmitAndWait(*server_.jobs, submit);
    const std::string data = DownloadArtifactBytes(*server_.artifacts, done.id(), "report.json");
    return data.empty() ? json{} : json::parse(data);
  }

  json ViaRest(const std::string& dataset) {
    const json seeds = json::array({{{"role", "SEED_ROLE_GROUND"}, {"points", {Point(GroundSeed())}}},
                                    {{"role", "SEED_ROLE_COMPONENT"}, {"points", {Point(ComponentSeed())}}}});
    const json submit = {{"type", "JOB_TYPE_MEASURE"}, {"inputs", {{{"datasetId", dataset}}}}, {"seeds", seeds}};
    return SubmitOverRestAndGetReport(server_.http_port(), submit);
  }

#ifdef ASBUILT_CLI_PATH
  json ViaCli() {
    const std::string seeds_file = dir_.File("seeds.json");
    const Eigen::Vector3d g = GroundSeed(), c = ComponentSeed();
    WriteFile(seeds_file, json{{"ground", {g.x(), g.y(), g.z()}}, {"component", {c.x(), c.y(), c.z()}}}.dump());
    const std::string out = dir_.File("cli-out");
    DaemonProcess cli(ASBUILT_CLI_PATH, {"run", "measure", "--in", ply_, "--seeds", seeds_file, "--out", out},
                      dir_.File("cli.stderr"));
    EXPECT_TRUE(cli.started()) << cli.start_error();
    const auto code = cli.Wait(std::chrono::minutes(5));
    EXPECT_EQ(code, 0) << cli.Stderr();
    return json::parse(ReadWholeFile(out + "/report.json"));
  }
#endif

  TempDir dir_;
  RunningServer server_{dir_.File("data"), dir_.File("asbuiltd.log")};
  std::string ply_;
};

TEST_F(MeasureEndToEnd, TheSameSeedsThroughGrpcRestAndRunGiveTheSameReport) {
  const std::string dataset = Upload();
  ASSERT_FALSE(dataset.empty());
  const json grpc_report = ViaGrpc(dataset);
  ASSERT_TRUE(grpc_report.contains("edges")) << grpc_report.dump();
  // The block without its bottom: 5 planes, 8 lines, 4 corners (the top's),
  // 4 closed top edges of the true lengths and 4 open vertical ones.
  EXPECT_EQ(grpc_report.at("planes").size(), 5u);
  EXPECT_EQ(grpc_report.at("corners").size(), 4u);
  ASSERT_EQ(grpc_report.at("edges").size(), 8u);
  for (const json& e : grpc_report.at("edges")) {
    if (e.at("open").get<bool>()) continue;
    const double length = e.at("length");
    EXPECT_TRUE(std::abs(length - kBoxSize.x()) < 0.002 || std::abs(length - kBoxSize.y()) < 0.002) << e.dump();
    EXPECT_NEAR(e.at("start")[2].get<double>(), kOrigin.z() + kBoxSize.z(), 0.002);  // global heights
  }
  EXPECT_TRUE(grpc_report.at("partial").get<bool>());
  const json rest_report = ViaRest(dataset);
  for (const char* key : {"planes", "lines", "edges", "corners", "dimensions"}) {
    EXPECT_EQ(rest_report.at(key), grpc_report.at(key)) << key;
  }
#ifdef ASBUILT_CLI_PATH
  const json cli_report = ViaCli();
  for (const char* key : {"planes", "lines", "edges", "corners", "dimensions"}) {
    EXPECT_EQ(cli_report.at(key), grpc_report.at(key)) << key;
  }
#endif
}

}  // namespace
}  // namespace asbuilt::testing
