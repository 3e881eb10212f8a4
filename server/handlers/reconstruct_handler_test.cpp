#include "server/handlers/reconstruct_handler.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>

#include "core/image/image_test_files.h"
#include "core/io/cloud_io.h"
#include "core/synth/jpeg_exif_writer.h"
#include "server/handlers/handler_test_fixture.h"

namespace asbuilt::handlers {
namespace {

using image::testing::Bytes;
using image::testing::Container;
using image::testing::ExifSpec;
using image::testing::File;
using image::testing::MakeJpeg;
using image::testing::Member;

// Photos of nothing in particular: uniform noise, different per seed, so
// SIFT finds features but no two photos share a scene.
Bytes NoisePhoto(uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> rgb(160 * 120 * 3);
  for (auto& v : rgb) v = static_cast<uint8_t>(rng() & 0xFF);
  synth::JpegImage image;
  image.width = 160, image.height = 120, image.rgb = rgb;
  auto bytes = synth::EncodeJpeg(image);
  EXPECT_TRUE(bytes.ok());
  return bytes.ok() ? *bytes : Bytes{};
}

ExifSpec Gps(double lat) {
  ExifSpec spec;
  spec.make = "AsBuilt";
  spec.model = "Test";
  spec.focal_length_mm = 8.8;
  spec.latitude_deg = lat, spec.longitude_deg = 13.4, spec.altitude_m = 40.0;
  return spec;
}

class ReconstructHandlerTest : public testing::HandlerTest {
 protected:
  std::string AddImageSet(const std::vector<Member>& members, const std::string& name = "photos.tar") {
    const std::string path = tmp_.File(name);
    image::testing::WriteArchive(path, Container::kTar, members);
    return AddDataset(storage::DatasetKind::kImageSet, asbuilt::testing::ReadFile(path), "site photos", name,
                      "application/x-tar");
  }

  Status Reconstruct(const std::string& dataset, const v1::ReconstructParams& params = {}) {
    v1::SubmitJobRequest request;
    request.set_type(v1::JOB_TYPE_RECONSTRUCT);
    *request.mutable_params()->mutable_reconstruct() = params;
    request.add_inputs()->set_dataset_id(dataset);
    job_ = QueueJob(request, "", "reconstruct");
    ReconstructHandler handler;
    return RunJob(handler, job_);
  }

  // The job's workspace is gone whatever happened.
  void ExpectNoWorkspaceLeft() {
    for (const auto& entry : std::filesystem::directory_iterator(dir_->tmp_dir())) {
      EXPECT_EQ(entry.path().filename().string().find("reconstruct"), std::string::npos) << entry.path();
    }
  }

  std::string job_;
};

TEST_F(ReconstructHandlerTest, OnePhotoIsRefused) {
  const Status st = Reconstruct(AddImageSet({File("a.jpg", MakeJpeg(64, 48, Gps(52.5)))}));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(st.error().message.find("at least 2 overlapping photos"), std::string::npos) << st.error().message;
  ExpectNoWorkspaceLeft();
}

TEST_F(ReconstructHandlerTest, CorruptJpegNamesTheMember) {
  Bytes cut = MakeJpeg(64, 48, Gps(52.5));
  cut.resize(cut.size() - 20);
  const Status st = Reconstruct(AddImageSet({File("good.jpg", MakeJpeg(64, 48, Gps(52.5))), File("dir/bad.jpg", cut)}));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(st.error().message.find("dir/bad.jpg"), std::string::npos) << st.error().message;
  // The server's own paths stay out of the message.
  EXPECT_EQ(st.error().message.find(dir_->tmp_dir().string()), std::string::npos) << st.error().message;
}

TEST_F(ReconstructHandlerTest, PhotosWithoutExifAreRefusedUnlessGpsIsIgnored) {
  const std::string set = AddImageSet({File("a.jpg", MakeJpeg(64, 48)), File("b.jpg", MakeJpeg(64, 48))});
  const Status st = Reconstruct(set);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(st.error().message.find("none of the 2 photos has EXIF"), std::string::npos) << st.error().message;
  ExpectNoWorkspaceLeft();
}

TEST_F(ReconstructHandlerTest, ArchiveWithoutJpegAndWrongInputKind) {
  const Status none = Reconstruct(AddImageSet({File("notes.txt", std::string("hello"))}));
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(none.error().message.find("no JPEG images"), std::string::npos) << none.error().message;

  const Status cloud = Reconstruct(AddCloudDataset(testing::RackUpload(), "scan", "scan.ply"));
  ASSERT_FALSE(cloud.ok());
  EXPECT_EQ(cloud.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(cloud.error().message.find("needs an image set"), std::string::npos);
}

TEST_F(ReconstructHandlerTest, UnrelatedPhotosAreDegenerate) {
  v1::ReconstructParams params;
  params.mutable_gps()->set_ignore_gps(true);  // noise has no EXIF
  const Status st = Reconstruct(
      AddImageSet({File("a.jpg", NoisePhoto(1)), File("b.jpg", NoisePhoto(2)), File("c.jpg", NoisePhoto(3))}), params);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kDegenerate) << st.error().ToString();
  EXPECT_NE(st.error().message.find("overlap"), std::string::npos) << st.error().message;
  ExpectNoWorkspaceLeft();
}

// Three real phone photos of a Berlin street (OpenSfM's sample) with GPS.
TEST_F(ReconstructHandlerTest, RealPhotosGiveEveryOutput) {
  ASBUILT_REQUIRE_REAL_DATA(first, "opensfm-berlin-images/images/01.jpg");
  std::vector<Member> members;
  for (const char* name : {"01.jpg", "02.jpg", "03.jpg"}) {
    const std::string bytes = asbuilt::testing::ReadFile((first.parent_path() / name).string());
    members.push_back(File(std::string("berlin/") + name, Bytes(bytes.begin(), bytes.end())));
  }
  v1::ReconstructParams params;
  params.set_max_image_size(640);
  params.mutable_gps()->set_alignment_max_error(20.0);  // phone GPS
  params.mutable_dense()->set_method(v1::DENSE_METHOD_CPU);
  params.mutable_dense()->set_max_image_size(320);
  params.mutable_dense()->set_source_views(2);
  const Status st = Reconstruct(AddImageSet(members), params);
  ASSERT_TRUE(st.ok()) << st.error().ToString();
  for (const char* name : {"dense.ply", "sparse.ply", "cameras.json", "report.json"}) {
    EXPECT_TRUE(Artifact(job_, name).has_value()) << name;
  }
  const auto report = nlohmann::json::parse(BlobBytes(Artifact(job_, "report.json")->sha256));
  EXPECT_EQ(report["images"]["given"], 3);
  EXPECT_EQ(report["images"]["registered"], 3);
  EXPECT_EQ(report["scale"], "metric");
  EXPECT_GT(report["alignment"]["scale_factor"].get<double>(), 0.0);
  EXPECT_GT(report["points"]["dense"].get<int>(), 100);
  EXPECT_NEAR(report["enu_origin"]["latitude_deg"].get<double>(), 52.52, 0.01);
  EXPECT_TRUE(report["times"].is_array());
  const std::string dense = BlobBytes(Artifact(job_, "dense.ply")->sha256);
  EXPECT_NE(dense.find("comment crs ENU:52.5"), std::string::npos);
  const auto datasets = DatasetsFrom(job_);
  ASSERT_EQ(datasets.size(), 1u);
  EXPECT_EQ(datasets[0].name, "site photos (dense)");
  const auto cameras = nlohmann::json::parse(BlobBytes(Artifact(job_, "cameras.json")->sha256));
  EXPECT_EQ(cameras["images"].size(), 3u);
  EXPECT_TRUE(cameras["images"][0]["registered"].get<bool>());
  ExpectNoWorkspaceLeft();
}

}  // namespace
}  // namespace asbuilt::handlers
