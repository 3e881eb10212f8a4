#include "server/inspect/image_set_inspector.h"

#include <gtest/gtest.h>

#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "core/image/image_test_files.h"
#include "core/io/cloud_io.h"
#include "server/inspect/dataset_inspector.h"
#include "server/inspect/inspect_test_util.h"
#include "tests/support/test_support.h"

namespace asbuilt::inspect {
namespace {

namespace it = ::asbuilt::image::testing;
using ::asbuilt::testing::TempDir;

it::ExifSpec Gps(double lat, double lon, const char* model) {
  it::ExifSpec s;
  s.make = "DJI";
  s.model = model;
  s.latitude_deg = lat;
  s.longitude_deg = lon;
  s.altitude_m = 120.0;
  return s;
}

std::vector<it::Member> Flight() {
  return {
      {"flight/", {}, it::Member::kDir, {}},
      it::File("flight/DJI_0001.JPG", it::MakeJpeg(5472, 3648, Gps(47.1, 8.5, "FC6310"))),
      it::File("flight/DJI_0002.JPG", it::MakeJpeg(5472, 3648, Gps(47.2, 8.6, "FC6310"))),
      it::File("flight/ground_1.jpeg", it::MakeJpeg(5472, 3648, it::ExifSpec{.make = "Canon", .model = "EOS R5"})),
      it::File("flight/bare.jpg", it::MakeJpeg(5472, 3648)),
      it::File("flight/readme.txt", std::string("not an image")),
      it::File("__MACOSX/flight/._DJI_0001.JPG", it::Bytes{0, 5, 22, 7, 0, 2}),
  };
}

class ImageSetContainers : public ::testing::TestWithParam<it::Container> {};

TEST_P(ImageSetContainers, CountsImagesGpsCamerasAndSize) {
  TempDir dir;
  const std::string path = dir.File("upload");
  it::WriteArchive(path, GetParam(), Flight());
  auto m = InspectDataset(storage::DatasetKind::kImageSet, path);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  const char* format = GetParam() == it::Container::kZip ? "zip" : GetParam() == it::Container::kTarGz ? "tgz" : "tar";
  EXPECT_EQ(m->format(), format);
  const auto& s = m->image_set();
  EXPECT_EQ(s.image_count(), 4u);
  EXPECT_EQ(s.images_with_gps(), 2u);
  EXPECT_EQ(s.width(), 5472u);
  EXPECT_EQ(s.height(), 3648u);
  ASSERT_EQ(s.camera_models_size(), 2);
  EXPECT_EQ(s.camera_models(0), "Canon EOS R5");
  EXPECT_EQ(s.camera_models(1), "DJI FC6310");
  ASSERT_EQ(s.images_without_gps_size(), 2);
  EXPECT_EQ(s.images_without_gps(0), "flight/ground_1.jpeg");
  EXPECT_EQ(s.images_without_gps(1), "flight/bare.jpg");
}

INSTANTIATE_TEST_SUITE_P(TarTgzZip, ImageSetContainers,
                         ::testing::Values(it::Container::kTar, it::Container::kTarGz, it::Container::kZip));

TEST(InspectImageSet, DifferentSizesGiveZeroAndTheGpsListIsCapped) {
  TempDir dir;
  std::vector<it::Member> members;
  for (int i = 0; i < 130; ++i) {
    members.push_back(it::File("img_" + std::to_string(i) + ".jpg", it::MakeJpeg(i == 7 ? 640 : 800, 600)));
  }
  const std::string path = dir.File("many.tar");
  it::WriteArchive(path, it::Container::kTar, members);
  auto m = InspectImageSet(path);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->image_set().image_count(), 130u);
  EXPECT_EQ(m->image_set().images_with_gps(), 0u);
  EXPECT_EQ(m->image_set().width(), 0u);
  EXPECT_EQ(m->image_set().height(), 0u);
  EXPECT_EQ(m->image_set().images_without_gps_size(), 100);
  EXPECT_EQ(m->image_set().images_without_gps(99), "img_99.jpg");
  EXPECT_TRUE(m->image_set().camera_models().empty());
}

TEST(InspectImageSet, ArchiveWithoutImagesIsInvalidData) {
  TempDir dir;
  const std::string path = dir.File("docs.zip");
  it::WriteArchive(path, it::Container::kZip, {it::File("a.txt", std::string("x")), it::File("._b.jpg", std::string("y"))});
  auto m = InspectImageSet(path);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(m.error().message.find("no JPEG images in archive " + path), std::string::npos) << m.error().message;
}

TEST(InspectImageSet, BrokenImageOrArchiveNamesArchiveAndMember) {
  TempDir dir;
  it::Bytes cut = it::MakeJpeg(100, 100, Gps(1, 2, "X"));
  cut.resize(cut.size() - 3);
  const std::string path = dir.File("set.tgz");
  it::WriteArchive(path, it::Container::kTarGz, {it::File("ok.jpg", it::MakeJpeg(100, 100)), it::File("cut.jpg", cut)});
  auto m = InspectImageSet(path);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(m.error().message.find(path + ": member 'cut.jpg'"), std::string::npos) << m.error().message;
  EXPECT_NE(m.error().message.find("truncated"), std::string::npos) << m.error().message;

  const std::string text_as_jpg = dir.File("t.tar");
  it::WriteArchive(text_as_jpg, it::Container::kTar, {it::File("notes.jpg", std::string("hello"))});
  auto t = InspectImageSet(text_as_jpg);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("member 'notes.jpg'"), std::string::npos) << t.error().message;

  const std::string full = dir.File("full.tar");
  it::WriteArchive(full, it::Container::kTar, {it::File("a.jpg", it::Bytes(50000, 1)), it::File("b.jpg", it::MakeJpeg(9, 9))});
  const std::string bytes = ::asbuilt::testing::ReadFile(full);
  const std::string truncated = dir.File("truncated.tar");
  ::asbuilt::testing::WriteFile(truncated, bytes.substr(0, 20000));
  auto tr = InspectImageSet(truncated);
  ASSERT_FALSE(tr.ok());
  EXPECT_EQ(tr.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(tr.error().message.find(truncated), std::string::npos);
  EXPECT_NE(tr.error().message.find("a.jpg"), std::string::npos) << tr.error().message;
}

TEST(InspectImageSet, WrongKindSaysWhatTheFileLooksLike) {
  TempDir dir;
  const std::string ply = dir.File("scan.ply");
  ASSERT_TRUE(io::WritePointCloud(ply, testing::MakeGridCloud(10, 0.1, {0, 0, 0})).ok());
  auto p = InspectDataset(storage::DatasetKind::kImageSet, ply);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(p.error().message.find("looks like a PLY point cloud, not an image archive"), std::string::npos)
      << p.error().message;
  const std::string jpeg = dir.File("one.jpg");
  const it::Bytes one = it::MakeJpeg(10, 10);
  ::asbuilt::testing::WriteFile(jpeg, std::string(one.begin(), one.end()));
  auto j = InspectImageSet(jpeg);
  ASSERT_FALSE(j.ok());
  EXPECT_NE(j.error().message.find("looks like a single JPEG image, not an image archive"), std::string::npos);
  const std::string empty = dir.File("empty");
  ::asbuilt::testing::WriteFile(empty, "");
  auto e = InspectImageSet(empty);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("empty"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::inspect
