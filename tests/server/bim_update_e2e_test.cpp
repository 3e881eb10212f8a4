// Issue 7's interface: a generated floor's design IFC and its unregistered,
// georeferenced scan go to the real asbuiltd (uploaded over gRPC, the job
// submitted over gRPC and watched) and through `asbuilt run bim_update
// --in SCAN --design DESIGN.ifc --out DIR` (no server): both give the
// updated IFC, report.json, deviation.png and classes.ply, the same
// verdicts, a registration within millimetres, and an updated file our
// reader opens with every design GUID.
// Eigen (through running_server.h) before httplib.h (see fit_pipes_e2e_test.cpp).
#include "tests/server/running_server.h"
#include "core/bim/ifc_design_reader.h"
#include "core/io/cloud_io.h"
#include "core/synth/mep_ceiling_scene.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

using nlohmann::json;

class BimUpdateEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    synth::MepCeilingOptions o;
    o.width_m = 14;
    o.depth_m = 10;
    o.components = 50;
    o.target_points = 400'000;
    auto scene = synth::BuildMepCeilingScene(o, 11);
    ASSERT_TRUE(scene.ok()) << scene.error().ToString();
    scene_ = std::move(*scene);
    scan_ = dir_.File("scan.ply");
    design_ = dir_.File("floor.ifc");
    ASSERT_TRUE(io::WritePointCloud(scan_, scene_.scan).ok());
    WriteFile(design_, scene_.design_ifc);
    ASSERT_TRUE(server_.Start());
  }

  std::string Upload(const std::string& path, const std::string& name, v1::DatasetKind kind) {
    v1::UploadStatus status;
    const grpc::Status st = StreamUpload(*server_.datasets, ReadWholeFile(path), name, &status, nullptr, kind);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return status.dataset().id();
  }

  // The job through gRPC; the artifacts' bytes by name.
  std::map<std::string, std::string> ViaGrpc() {
    const std::string scan = Upload(scan_, "scan.ply", v1::DATASET_KIND_POINT_CLOUD);
    const std::string design = Upload(design_, "floor.ifc", v1::DATASET_KIND_DESIGN_MODEL);
    v1::SubmitJobRequest submit;
    submit.set_type(v1::JOB_TYPE_BIM_UPDATE);
    submit.add_inputs()->set_dataset_id(scan);
    submit.mutable_params()->mutable_bim_update()->mutable_design()->set_dataset_id(design);
    const v1::Job done = SubmitAndWait(*server_.jobs, submit);
    std::map<std::string, std::string> out;
    for (const auto& a : done.artifacts()) out[a.name()] = DownloadArtifactBytes(*server_.artifacts, done.id(), a.name());
    return out;
  }

  std::string ViaCli() {
    const std::string out = dir_.File("cli-out");
    DaemonProcess cli(ASBUILT_CLI_PATH, {"run", "bim_update", "--in", scan_, "--design", design_, "--out", out},
                      dir_.File("cli.stderr"));
    EXPECT_TRUE(cli.started()) << cli.start_error();
    EXPECT_EQ(cli.Wait(std::chrono::minutes(10)), 0) << cli.Stderr();
    return out;
  }

  TempDir dir_;
  RunningServer server_{dir_.File("data"), dir_.File("asbuiltd.log")};
  synth::MepCeilingScene scene_;
  std::string scan_, design_;
};

// What two runs must agree on: every component's verdict and geometry.
json Verdicts(const json& report) {
  json out = json::array();
  for (const json& c : report.at("components"))
    out.push_back({{"guid", c.at("guid")}, {"status", c.at("status")}, {"as_built", c.at("as_built")}});
  return out;
}

TEST_F(BimUpdateEndToEnd, GrpcAndRunGiveTheUpdatedIfcAndTheSameReport) {
  auto artifacts = ViaGrpc();
  for (const char* name : {"floor_updated.ifc", "report.json", "deviation.png", "classes.ply"})
    ASSERT_TRUE(artifacts.count(name)) << name;
  const json report = json::parse(artifacts["report.json"]);
  EXPECT_EQ(report.at("units"), "m");
  EXPECT_EQ(report.at("design").at("schema"), "IFC4");
  // Registration: the scan's stations land where the truth puts them.
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = report.at("registration").at("scan_to_design")[r][c].get<double>();
  const Eigen::Isometry3d found(m);
  for (const Eigen::Vector3d& s : scene_.stations)
    EXPECT_LT((found * (scene_.scan_to_design.inverse() * s) - s).norm(), 0.005);
  EXPECT_LE(report.at("registration").at("icp_rmse").get<double>(), 0.005);
  // Every design component has a verdict, with its GUID.
  std::set<std::string> guids;
  for (const json& c : report.at("components")) guids.insert(c.at("guid").get<std::string>());
  for (const auto& c : scene_.design.components) EXPECT_TRUE(guids.count(c.guid)) << c.guid;
  EXPECT_GE(report.at("summary").at("missing").get<int>(), 1);
  EXPECT_GE(report.at("summary").at("extra").get<int>(), 1);
  EXPECT_EQ(artifacts["deviation.png"].substr(1, 3), "PNG");
  // classes.ply is a dataset too (the dashboard opens it with its class palette).
  v1::ListDatasetsRequest list;
  v1::ListDatasetsResponse datasets;
  auto context = CallContext();
  ASSERT_TRUE(server_.datasets->ListDatasets(context.get(), list, &datasets).ok());
  bool classes = false;
  for (const auto& d : datasets.datasets()) classes = classes || d.name().find("bim_update classes") != std::string::npos;
  EXPECT_TRUE(classes);
  // The updated IFC: our reader opens it, every design GUID is in it.
  auto file = bim::Step21File::Parse(artifacts["floor_updated.ifc"], "floor_updated.ifc");
  ASSERT_TRUE(file.ok()) << file.error().ToString();
  auto updated = bim::ReadIfcDesign(*file);
  ASSERT_TRUE(updated.ok()) << updated.error().ToString();
  std::set<std::string> updated_guids;
  for (const auto& c : updated->components) updated_guids.insert(c.guid);
  for (const auto& c : scene_.design.components) EXPECT_TRUE(updated_guids.count(c.guid)) << c.guid;
  EXPECT_EQ(updated->components.size(),
            scene_.design.components.size() + static_cast<size_t>(report.at("summary").at("extra").get<int>()));

  // The same through `asbuilt run`: the same verdicts to the last digit.
  const std::string out = ViaCli();
  const json cli_report = json::parse(ReadWholeFile(out + "/report.json"));
  EXPECT_EQ(Verdicts(cli_report), Verdicts(report));
  EXPECT_EQ(ReadWholeFile(out + "/floor_updated.ifc"), artifacts["floor_updated.ifc"]);
}

}  // namespace
}  // namespace asbuilt::testing
