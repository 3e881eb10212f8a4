// The preprocess job end to end on a real store: a synthetic georeferenced
// pipe-rack scan in, the cleaned cloud, report.json and a registered
// dataset out, checked against the core functions run directly and against
// the scan's ground truth.
#include "server/handlers/preprocess_handler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "core/geometry/cloud_statistics.h"
#include "core/geometry/duplicate_removal.h"
#include "core/geometry/kdtree.h"
#include "core/geometry/statistical_outlier_removal.h"
#include "core/geometry/voxel_downsample.h"
#include "server/handlers/builtin_handlers.h"
#include "server/handlers/handler_test_fixture.h"
#include "server/jobs/scheduler.h"
#include "server/storage/sha256.h"

namespace asbuilt::handlers {
namespace {

using testing::HandlerTest;
using testing::kGeoOrigin;
using testing::kInjectedOutlierLabel;
using testing::kInjectedOutliers;

class PreprocessHandlerTest : public HandlerTest {
 protected:
  void SetUp() override {
    HandlerTest::SetUp();
    rack_id_ = AddCloudDataset(testing::RackUpload(), "Pipe rack, north bay", "rack.ply", "tok_0123");
    input_path_ = tmp_.File("rack.ply");
  }

  // Runs a preprocess job on the rack dataset.
  Status Run(const v1::PreprocessParams& params, std::string* job_id = nullptr) {
    const std::string id = QueueJob(PreprocessRequest(rack_id_, params), "tok_0123");
    if (job_id) *job_id = id;
    return RunJob(handler_, id);
  }

  PointCloud ReadArtifactCloud(const std::string& job_id, const std::string& name) {
    auto artifact = Artifact(job_id, name);
    EXPECT_TRUE(artifact.has_value()) << name;
    if (!artifact) return {};
    auto path = blobs_->Path(artifact->sha256);
    auto read = io::ReadPointCloud(path->string());
    EXPECT_TRUE(read.ok()) << read.error().ToString();
    return read.ok() ? std::move(read->cloud) : PointCloud{};
  }

  nlohmann::json Report(const std::string& job_id) {
    auto artifact = Artifact(job_id, "report.json");
    EXPECT_TRUE(artifact.has_value());
    return artifact ? nlohmann::json::parse(BlobBytes(artifact->sha256)) : nlohmann::json{};
  }

  // The input as the handler reads it (same reader, same origin).
  PointCloud Input() {
    auto read = io::ReadPointCloud(input_path_);
    EXPECT_TRUE(read.ok());
    return std::move(read->cloud);
  }

  static uint32_t OriginalIndex(const PointCloud& cloud, size_t i) {
    const ScalarField* field = cloud.FindField("original_index");
    EXPECT_NE(field, nullptr);
    return field ? static_cast<uint32_t>(field->Get(i)) : 0;
  }

  PreprocessHandler handler_;
  std::string rack_id_;
  std::string input_path_;
};

TEST_F(PreprocessHandlerTest, CleansTheCloudAndRegistersItAsADatasetWithProvenance) {
  v1::PreprocessParams params;
  params.set_remove_duplicates(true);
  params.set_voxel_size(0.01);
  params.set_remove_outliers(true);
  std::string id;
  const Status status = Run(params, &id);
  ASSERT_TRUE(status.ok()) << status.error().ToString();

  // The same steps run directly on the same input give the same counts.
  PointCloud direct = Input();
  const size_t read_points = direct.size();
  auto dup = FindNearDuplicates(direct, {});
  ASSERT_TRUE(dup.ok());
  direct = direct.Gather(dup->kept);
  const size_t after_dup = direct.size();
  auto voxel = VoxelDownsample(direct, {.voxel_size = 0.01});
  ASSERT_TRUE(voxel.ok());
  direct = std::move(voxel.value());
  const KdTree tree(direct.positions());
  auto sor = FindStatisticalOutliers(direct, tree, {.k = 20, .std_ratio = 2.0});
  ASSERT_TRUE(sor.ok());
  const PointCloud cleaned = direct.Gather(sor->inliers);
  const KdTree cleaned_tree(cleaned.positions());
  auto scale = EstimateCloudScale(cleaned, cleaned_tree, {.threads = 2});
  ASSERT_TRUE(scale.ok());

  const nlohmann::json report = Report(id);
  std::map<std::string, nlohmann::json> steps;
  for (const auto& step : report["steps"]) steps[step["name"].get<std::string>()] = step;
  EXPECT_EQ(steps["read"]["points_out"], read_points);
  EXPECT_EQ(steps["duplicates"]["points_out"], after_dup);
  EXPECT_EQ(steps["voxel"]["points_out"], direct.size());
  EXPECT_EQ(steps["outliers"]["removed"], sor->outliers);
  EXPECT_EQ(report["output"]["points"], sor->inliers.size());
  EXPECT_EQ(report["parameters"]["duplicate_tolerance_m"], dup->tolerance);
  EXPECT_EQ(report["parameters"]["duplicate_tolerance_derived"], true);
  EXPECT_EQ(report["parameters"]["outliers"]["k"], 20);
  EXPECT_EQ(report["parameters"]["outliers"]["std_ratio"], 2.0);
  EXPECT_EQ(report["input"]["dataset_id"], rack_id_);
  for (const std::string name : {"read", "finite", "duplicates", "voxel", "outliers", "measure", "write"}) {
    EXPECT_GE(steps[name]["seconds"].get<double>(), 0.0) << name;
  }
  // Spacing and noise of the output, as measured directly; at least the grid's pitch.
  EXPECT_DOUBLE_EQ(report["results"]["scale"]["spacing_m"].get<double>(), scale->spacing);
  EXPECT_DOUBLE_EQ(report["results"]["scale"]["noise_m"].get<double>(), scale->noise);
  EXPECT_GT(scale->spacing, 0.008);
  const auto origin = report["origin"];
  EXPECT_LT(std::abs(origin[0].get<double>() - kGeoOrigin.x()), kMaxLocalOffset);
  EXPECT_LT(std::abs(origin[1].get<double>() - kGeoOrigin.y()), kMaxLocalOffset);

  // The artifact is the cloud: its bytes hash to its record.
  auto cloud = Artifact(id, "cloud.ply");
  ASSERT_TRUE(cloud.has_value());
  const std::string bytes = BlobBytes(cloud->sha256);
  EXPECT_EQ(storage::Sha256Hex(bytes), cloud->sha256);
  EXPECT_EQ(bytes.size(), cloud->size);
  EXPECT_EQ(cloud->media_type, "application/x-ply");
  EXPECT_EQ(report["output"]["sha256"], cloud->sha256);
  const PointCloud out = ReadArtifactCloud(id, "cloud.ply");
  EXPECT_EQ(out.size(), sor->inliers.size());

  // The far outliers are gone (labels survive the voxel grid by majority).
  size_t far_left = 0;
  for (const int32_t label : out.labels()) far_left += label == kInjectedOutlierLabel;
  EXPECT_LE(far_left, kInjectedOutliers / 20) << "of " << kInjectedOutliers;
  EXPECT_TRUE(HasMessage(id, "removed " + std::to_string(sor->outliers) + " outliers ("));

  // The new dataset: the artifact's blob, provenance, metadata, owner.
  const auto datasets = DatasetsFrom(id);
  ASSERT_EQ(datasets.size(), 1u);
  const storage::DatasetRecord& ds = datasets[0];
  EXPECT_EQ(ds.name, "Pipe rack, north bay (preprocessed)");
  EXPECT_EQ(ds.kind, storage::DatasetKind::kPointCloud);
  EXPECT_EQ(ds.owner, "tok_0123");
  EXPECT_EQ(ds.source_job_id, id);
  EXPECT_EQ(ds.source_artifact, "cloud.ply");
  ASSERT_EQ(ds.files.size(), 1u);
  EXPECT_EQ(ds.files[0].sha256, cloud->sha256);
  EXPECT_EQ(ds.files[0].size, cloud->size);
  EXPECT_EQ(ds.files[0].name, "rack-preprocessed.ply");
  EXPECT_EQ(report["output"]["dataset_id"], ds.id);
  v1::DatasetMetadata metadata;
  ASSERT_TRUE(metadata.ParseFromString(ds.metadata));
  EXPECT_EQ(metadata.format(), "ply");
  EXPECT_EQ(metadata.point_cloud().point_count(), out.size());
  EXPECT_TRUE(metadata.point_cloud().georeferenced());
  EXPECT_NEAR(metadata.point_cloud().bounds().min().x(), out.GlobalBounds().min.x(), 1e-3);
  EXPECT_TRUE(HasMessage(id, "registered dataset " + ds.id));
  // Nothing is left in tmp/.
  EXPECT_TRUE(std::filesystem::is_empty(dir_->tmp_dir()));
}

TEST_F(PreprocessHandlerTest, NormalsOnPlanesAreWithinAFewDegreesAndPositionsKeepAMillimetre) {
  v1::PreprocessParams params;
  params.mutable_normals()->set_mode(v1::NORMALS_MODE_AUTO);
  params.set_morton_sort(true);
  std::string id;
  const Status status = Run(params, &id);
  ASSERT_TRUE(status.ok()) << status.error().ToString();
  const PointCloud out = ReadArtifactCloud(id, "cloud.ply");
  const PointCloud& truth = testing::RackScan();
  ASSERT_EQ(out.size(), truth.size());
  ASSERT_TRUE(out.has_normals());
  std::vector<double> plane_errors_deg;
  double worst_mm = 0.0;
  for (size_t i = 0; i < out.size(); ++i) {
    const uint32_t j = OriginalIndex(out, i);
    ASSERT_LT(j, truth.size());
    worst_mm = std::max(worst_mm, 1000.0 * (out.GlobalPosition(i) - truth.GlobalPosition(j)).norm());
    const int32_t label = truth.labels()[j];
    if (label != synth::Label(synth::SynthClass::kGround) && label != synth::Label(synth::SynthClass::kWall)) continue;
    const Eigen::Vector3f n = out.normals()[i];
    if (!n.allFinite()) continue;
    const double c = std::min(1.0, static_cast<double>(std::abs(n.normalized().dot(truth.normals()[j].normalized()))));
    plane_errors_deg.push_back(std::acos(c) * 180.0 / 3.141592653589793);
  }
  EXPECT_LT(worst_mm, 1.0);
  ASSERT_GT(plane_errors_deg.size(), 1000u);
  std::sort(plane_errors_deg.begin(), plane_errors_deg.end());
  RecordProperty("plane_points", static_cast<int>(plane_errors_deg.size()));
  RecordProperty("median_plane_normal_error_deg", std::to_string(plane_errors_deg[plane_errors_deg.size() / 2]));
  RecordProperty("p95_plane_normal_error_deg", std::to_string(plane_errors_deg[plane_errors_deg.size() * 95 / 100]));
  RecordProperty("worst_position_error_mm", std::to_string(worst_mm));
  // Measured: median 0.21 deg, 95th percentile 0.59 deg (near the wall-floor edge).
  EXPECT_LT(plane_errors_deg[plane_errors_deg.size() / 2], 0.5);
  EXPECT_LT(plane_errors_deg[plane_errors_deg.size() * 95 / 100], 2.0);
  const nlohmann::json report = Report(id);
  EXPECT_EQ(report["parameters"]["normals"]["mode"], "auto");
  EXPECT_GT(report["parameters"]["normals"]["radius_m"].get<double>(), 0.0);  // derived and reported
  v1::DatasetMetadata metadata;
  ASSERT_TRUE(metadata.ParseFromString(DatasetsFrom(id).at(0).metadata));
  const auto& names = metadata.point_cloud().attribute_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "normal"), names.end());
}

TEST_F(PreprocessHandlerTest, NormalsFaceAGeoreferencedViewpoint) {
  // 3 m above the middle of the rack, in the cloud's own (global) coordinates.
  const Eigen::Vector3d station = kGeoOrigin + Eigen::Vector3d(2.0, 1.0, 6.0);
  v1::PreprocessParams params;
  params.mutable_normals()->set_mode(v1::NORMALS_MODE_KNN);
  params.mutable_normals()->set_k(16);
  params.mutable_normals()->mutable_viewpoint()->set_x(station.x());
  params.mutable_normals()->mutable_viewpoint()->set_y(station.y());
  params.mutable_normals()->mutable_viewpoint()->set_z(station.z());
  std::string id;
  const Status status = Run(params, &id);
  ASSERT_TRUE(status.ok()) << status.error().ToString();
  const PointCloud out = ReadArtifactCloud(id, "cloud.ply");
  size_t facing = 0, valid = 0, floor_down = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector3d n = out.normals()[i].cast<double>();
    if (!n.allFinite()) continue;
    ++valid;
    facing += n.dot(station - out.GlobalPosition(i)) >= 0.0;
    // Floor points below the station: their normals point up, to it.
    floor_down += out.labels()[i] == synth::Label(synth::SynthClass::kGround) && n.z() < 0.0;
  }
  EXPECT_GT(valid, out.size() * 9 / 10);
  EXPECT_EQ(facing, valid);
  EXPECT_EQ(floor_down, 0u);
  const nlohmann::json viewpoint = Report(id)["parameters"]["normals"]["viewpoint"];
  EXPECT_DOUBLE_EQ(viewpoint[0].get<double>(), station.x());
  EXPECT_EQ(Report(id)["parameters"]["normals"]["k"], 16);
}

TEST_F(PreprocessHandlerTest, EveryOutputFormatKeepsGeoreferencedMillimetres) {
  const PointCloud input = Input();
  for (const auto& [format, extension, media] :
       {std::tuple{v1::CLOUD_FORMAT_LAS, "las", "application/vnd.las"},
        std::tuple{v1::CLOUD_FORMAT_PCD, "pcd", "application/x-pcd"},
        std::tuple{v1::CLOUD_FORMAT_PLY, "ply", "application/x-ply"}}) {
    v1::PreprocessParams params;
    params.set_output_format(format);
    params.set_drop_non_finite(true);  // PLY alone is no step
    std::string id;
    const Status status = Run(params, &id);
    ASSERT_TRUE(status.ok()) << extension << ": " << status.error().ToString();
    const std::string name = std::string("cloud.") + extension;
    auto artifact = Artifact(id, name);
    ASSERT_TRUE(artifact.has_value()) << name;
    EXPECT_EQ(artifact->media_type, media);
    const PointCloud out = ReadArtifactCloud(id, name);
    ASSERT_EQ(out.size(), input.size()) << name;
    double worst = 0.0;
    for (size_t i = 0; i < out.size(); ++i) {
      worst = std::max(worst, (out.GlobalPosition(i) - input.GlobalPosition(i)).norm());
    }
    EXPECT_LT(worst, 1e-3) << name;
    EXPECT_EQ(DatasetsFrom(id).at(0).files[0].media_type, media);
  }
}

TEST_F(PreprocessHandlerTest, VoxelOutputHasOnePointPerOccupiedVoxel) {
  constexpr double kVoxel = 0.05;
  v1::PreprocessParams params;
  params.set_voxel_size(kVoxel);
  std::string id;
  ASSERT_TRUE(Run(params, &id).ok());
  const PointCloud input = Input();  // voxels are aligned to the origin the reader chose
  const PointCloud out = ReadArtifactCloud(id, "cloud.ply");
  // Occupied voxels, computed as the grid does (local float offsets).
  using Cell = std::array<int64_t, 3>;
  auto cell_of = [&](const Eigen::Vector3d& local) {
    const Eigen::Vector3d c = (local / kVoxel).array().floor();
    return Cell{static_cast<int64_t>(c.x()), static_cast<int64_t>(c.y()), static_cast<int64_t>(c.z())};
  };
  std::set<Cell> occupied;
  for (const auto& p : input.positions()) occupied.insert(cell_of(p.cast<double>()));
  ASSERT_EQ(out.size(), occupied.size());
  auto direct = VoxelDownsample(input, {.voxel_size = kVoxel});
  ASSERT_TRUE(direct.ok());
  ASSERT_EQ(direct->size(), out.size());
  std::set<Cell> seen;
  for (size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector3d local = out.GlobalPosition(i) - input.origin();
    ASSERT_LT((out.GlobalPosition(i) - direct->GlobalPosition(i)).norm(), 1e-4) << i;
    // A centroid within float rounding of a voxel face may land on either
    // side after the file round trip; only the others are checked for
    // sharing a voxel.
    const Eigen::Vector3d frac = local / kVoxel - (local / kVoxel).array().floor().matrix();
    if ((frac.array() < 1e-4).any() || (frac.array() > 1.0 - 1e-4).any()) continue;
    const Cell c = cell_of(local);
    EXPECT_TRUE(occupied.count(c)) << i;
    EXPECT_TRUE(seen.insert(c).second) << "two points in one voxel at " << i;
  }
  EXPECT_GT(seen.size(), out.size() * 9 / 10);
  EXPECT_TRUE(HasMessage(id, "voxel grid 50.0 mm: " + std::to_string(input.size()) + " -> " +
                                 std::to_string(out.size()) + " points"));
}

TEST_F(PreprocessHandlerTest, CancelDuringNormalsListsNothing) {
  v1::PreprocessParams params;
  params.set_remove_outliers(true);
  params.mutable_normals()->set_mode(v1::NORMALS_MODE_AUTO);
  const std::string id = QueueJob(PreprocessRequest(rack_id_, params));
  std::vector<std::string> stages;
  bool requested = false;
  // Called after each progress write: the user cancels once the job is in
  // its normals stage.
  auto cancel_in_normals = [&] {
    const std::string stage = store_->GetJob(id)->stage;
    if (stages.empty() || stages.back() != stage) stages.push_back(stage);
    if (!requested && stage == "normals") requested = store_->CancelJob(id).ok();
    return false;
  };
  bool cancel_seen = false;
  const Status status = RunJob(handler_, id, cancel_in_normals, &cancel_seen);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kCancelled) << status.error().ToString();
  EXPECT_TRUE(cancel_seen);
  EXPECT_EQ(stages.back(), "normals");
  EXPECT_EQ(store_->GetJob(id)->state, storage::JobState::kCancelled);
  EXPECT_TRUE(store_->ListArtifacts(id)->empty());
  EXPECT_TRUE(DatasetsFrom(id).empty());
  EXPECT_TRUE(std::filesystem::is_empty(dir_->tmp_dir()));
}

TEST_F(PreprocessHandlerTest, ProgressStagesRunInOrderAndTheFractionNeverGoesBack) {
  v1::PreprocessParams params;
  params.set_remove_duplicates(true);
  params.set_voxel_size(0.01);
  params.set_remove_outliers(true);
  params.mutable_normals()->set_mode(v1::NORMALS_MODE_KNN);
  params.set_morton_sort(true);
  const std::string id = QueueJob(PreprocessRequest(rack_id_, params));
  std::vector<std::string> stages;
  double last = 0.0;
  bool backwards = false;
  auto watch = [&] {
    const storage::JobRecord job = store_->GetJob(id).value();
    if (stages.empty() || stages.back() != job.stage) stages.push_back(job.stage);
    backwards |= job.fraction < last;
    last = job.fraction;
    return false;
  };
  const Status status = RunJob(handler_, id, watch);
  ASSERT_TRUE(status.ok()) << status.error().ToString();
  EXPECT_FALSE(backwards);
  EXPECT_EQ(stages, (std::vector<std::string>{"read", "finite", "duplicates", "voxel", "outliers", "sort", "normals",
                                              "measure", "write", "register"}));
  EXPECT_GT(last, 0.9);
  EXPECT_LE(last, 1.0);
  EXPECT_EQ(Report(id)["parameters"]["normals"]["k"], 30);  // KNN default
}

TEST_F(PreprocessHandlerTest, InputOfTheWrongKindIsAFailedPrecondition) {
  const std::string ifc = AddDataset(storage::DatasetKind::kDesignModel, "ISO-10303-21;\nEND-ISO-10303-21;\n",
                                     "plant.ifc", "plant.ifc", "application/x-step");
  v1::PreprocessParams params;
  params.set_voxel_size(0.05);
  const std::string id = QueueJob(PreprocessRequest(ifc, params));
  const Status status = RunJob(handler_, id);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(status.error().message.find("design_model"), std::string::npos) << status.error().message;
  EXPECT_NE(status.error().message.find(ifc), std::string::npos);
  EXPECT_TRUE(store_->ListArtifacts(id)->empty());
}

TEST_F(PreprocessHandlerTest, MissingDatasetAndBrokenRequestsAreTypedErrors) {
  v1::PreprocessParams params;
  params.set_voxel_size(0.05);
  const std::string missing = storage::NewId(storage::IdKind::kDataset);
  const std::string id = QueueJob(PreprocessRequest(missing, params));
  Status status = RunJob(handler_, id);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kNotFound);
  EXPECT_NE(status.error().message.find(missing), std::string::npos);

  v1::SubmitJobRequest two = PreprocessRequest(rack_id_, params);
  two.add_inputs()->set_dataset_id(rack_id_);
  status = RunJob(handler_, QueueJob(two));
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(status.error().message.find("exactly one"), std::string::npos);

  v1::SubmitJobRequest wrong_type = PreprocessRequest(rack_id_, params);
  wrong_type.mutable_params()->mutable_segment();
  status = RunJob(handler_, QueueJob(wrong_type));
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);

  v1::PreprocessParams unknown_format;
  unknown_format.set_output_format(static_cast<v1::CloudFormat>(7));
  status = RunJob(handler_, QueueJob(PreprocessRequest(rack_id_, unknown_format)));
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(status.error().message.find("params.preprocess.output_format"), std::string::npos);

  storage::JobRecord garbage;
  garbage.id = storage::NewId(storage::IdKind::kJob);
  garbage.type = "preprocess";
  garbage.params = std::string("\xff\xff\xff", 3);
  ASSERT_TRUE(store_->InsertJob(garbage).ok());
  status = RunJob(handler_, garbage.id);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);
}

TEST_F(PreprocessHandlerTest, ReadsAnotherJobsArtifactAndNamesAMissingOne) {
  v1::PreprocessParams first;
  first.set_voxel_size(0.02);
  std::string upstream;
  ASSERT_TRUE(Run(first, &upstream).ok());

  v1::SubmitJobRequest request;
  request.set_type(v1::JOB_TYPE_PREPROCESS);
  request.mutable_params()->mutable_preprocess()->set_remove_outliers(true);
  request.add_inputs()->mutable_artifact()->set_job_id(upstream);
  request.mutable_inputs(0)->mutable_artifact()->set_artifact_name("cloud.ply");
  const std::string id = QueueJob(request);
  const Status status = RunJob(handler_, id);
  ASSERT_TRUE(status.ok()) << status.error().ToString();
  const nlohmann::json report = Report(id);
  EXPECT_EQ(report["input"]["source"], "artifact");
  EXPECT_EQ(report["input"]["job_id"], upstream);
  EXPECT_EQ(report["steps"][0]["points_out"], Report(upstream)["output"]["points"]);
  EXPECT_EQ(DatasetsFrom(id).at(0).name, "Pipe rack, north bay (preprocessed) (preprocessed)");

  request.mutable_inputs(0)->mutable_artifact()->set_artifact_name("dense.ply");
  const Status missing = RunJob(handler_, QueueJob(request));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(missing.error().message.find("job " + upstream + " (succeeded) has no artifact dense.ply"),
            std::string::npos)
      << missing.error().message;

  request.mutable_inputs(0)->mutable_artifact()->set_artifact_name("report.json");
  const Status not_a_cloud = RunJob(handler_, QueueJob(request));
  ASSERT_FALSE(not_a_cloud.ok());
  EXPECT_EQ(not_a_cloud.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(not_a_cloud.error().message.find("application/json"), std::string::npos);
}

TEST_F(PreprocessHandlerTest, NonFinitePointsFailWithTheirCountAndOffsetOrAreDropped) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 30\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n";
  for (int i = 0; i < 30; ++i) {
    const bool bad = i == 4 || i == 17;
    ply += bad ? "nan 4000000 100\n" : std::to_string(500000.0 + 0.01 * i) + " 4000000.5 100.25\n";
  }
  const std::string ds = AddDataset(storage::DatasetKind::kPointCloud, ply, "line", "line.ply", "application/x-ply");
  v1::PreprocessParams params;
  params.set_morton_sort(true);
  const Status refused = RunJob(handler_, QueueJob(PreprocessRequest(ds, params)));
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(refused.error().message.find("2 points have a NaN/Inf coordinate"), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find("byte"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find(ds), std::string::npos);

  params.set_drop_non_finite(true);
  const std::string dropped_id = QueueJob(PreprocessRequest(ds, params));
  const Status dropped = RunJob(handler_, dropped_id);
  ASSERT_TRUE(dropped.ok()) << dropped.error().ToString();
  EXPECT_TRUE(HasMessage(dropped_id, "non-finite points found: 2, dropped"));
  const PointCloud out = ReadArtifactCloud(dropped_id, "cloud.ply");
  ASSERT_EQ(out.size(), 28u);
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out.GlobalPosition(i).y(), 4000000.5, 1e-3);
    EXPECT_NEAR(out.GlobalPosition(i).z(), 100.25, 1e-3);
  }
}

// Voxels are aligned to the cloud's origin, which the reader puts inside the
// cloud: a 10 km grid leaves one point per octant around it.
TEST_F(PreprocessHandlerTest, TenKilometreVoxelLeavesAPointPerOctantAndSaysWhatWasSkipped) {
  v1::PreprocessParams params;
  params.set_remove_duplicates(true);
  params.set_voxel_size(10000.0);
  params.set_remove_outliers(true);
  params.mutable_outliers()->set_k(1000);
  params.mutable_normals()->set_mode(v1::NORMALS_MODE_AUTO);
  params.set_morton_sort(true);
  params.set_output_format(v1::CLOUD_FORMAT_LAS);
  std::string id;
  const Status status = Run(params, &id);
  ASSERT_TRUE(status.ok()) << status.error().ToString();
  std::set<int> octants;
  const PointCloud input = Input();
  for (const auto& p : input.positions()) octants.insert((p.x() < 0) + 2 * (p.y() < 0) + 4 * (p.z() < 0));
  const size_t points = ReadArtifactCloud(id, "cloud.las").size();
  EXPECT_EQ(points, octants.size());
  EXPECT_LE(points, 8u);
  EXPECT_TRUE(HasMessage(id, "outliers skipped"));
  EXPECT_TRUE(HasMessage(id, "normals skipped"));
  const nlohmann::json report = Report(id);
  EXPECT_EQ(report["output"]["points"], points);
  EXPECT_TRUE(report["results"]["scale"].contains("not_measured"));
}

TEST_F(PreprocessHandlerTest, AnEmptyCloudFailsAsInvalidData) {
  const std::string empty = AddDataset(storage::DatasetKind::kPointCloud,
                                       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                       "property float z\nend_header\n",
                                       "nothing", "nothing.ply", "application/x-ply");
  v1::PreprocessParams params;
  params.set_voxel_size(0.1);
  const Status status = RunJob(handler_, QueueJob(PreprocessRequest(empty, params)));
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(status.error().message.find("no points"), std::string::npos) << status.error().message;
}

TEST_F(PreprocessHandlerTest, RunsThroughTheSchedulerToSuccess) {
  jobs::HandlerRegistry registry;
  ASSERT_TRUE(RegisterBuiltinHandlers(registry).ok());
  EXPECT_EQ(registry.Types(), (std::vector<std::string>{"bim_update", "fit_pipes", "measure", "preprocess", "reconstruct", "segment"}));
  EXPECT_EQ(RegisterBuiltinHandlers(registry).error().code, ErrorCode::kAlreadyExists);
  jobs::SchedulerOptions options;
  options.concurrent_jobs = 1;
  options.threads_per_job = 2;
  options.poll_interval = std::chrono::milliseconds(20);
  options.progress_interval = std::chrono::milliseconds(5);
  jobs::Scheduler scheduler(*store_, *blobs_, registry, options);
  ASSERT_TRUE(scheduler.Start().ok());

  v1::PreprocessParams params;
  params.set_remove_outliers(true);
  params.set_voxel_size(0.02);
  const v1::SubmitJobRequest request = PreprocessRequest(rack_id_, params);
  storage::JobRecord job;
  job.id = storage::NewId(storage::IdKind::kJob);
  job.type = "preprocess";
  job.params = request.SerializeAsString();
  job.input_dataset_ids = {rack_id_};
  ASSERT_TRUE(store_->InsertJob(job).ok());
  scheduler.Wake();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  storage::JobRecord now;
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    now = store_->GetJob(job.id).value();
  } while (!storage::IsTerminal(now.state) && std::chrono::steady_clock::now() < deadline);
  scheduler.Stop();
  ASSERT_EQ(now.state, storage::JobState::kSucceeded) << (now.error ? now.error->ToString() : "");
  EXPECT_DOUBLE_EQ(now.fraction, 1.0);
  const std::vector<storage::ArtifactRecord> artifacts = store_->ListArtifacts(job.id).value();
  ASSERT_EQ(artifacts.size(), 2u);
  ASSERT_EQ(DatasetsFrom(job.id).size(), 1u);
  for (const auto& artifact : artifacts) EXPECT_TRUE(blobs_->Verify(artifact.sha256).ok());
}

}  // namespace
}  // namespace asbuilt::handlers
