#include "core/cad/label_colours.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "core/io/cloud_io.h"
#include "tests/support/test_support.h"

namespace asbuilt::cad {
namespace {

double Distance(Rgb16 a, Rgb16 b) {
  const double dr = (a.r - b.r) / 257.0, dg = (a.g - b.g) / 257.0, db = (a.b - b.b) / 257.0;
  return std::sqrt(dr * dr + dg * dg + db * db);  // in 8-bit units
}

TEST(LabelColours, DeterministicAndUnlabelledIsGrey) {
  EXPECT_EQ(LabelColour(-1), kUnlabelledColour);
  EXPECT_EQ(LabelColour(-7), kUnlabelledColour);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(LabelColour(k), LabelColour(k));
  EXPECT_EQ(LabelColour(0), (Rgb16{0xF3 * 257, 0xC3 * 257, 0x00}));
}

TEST(LabelColours, FirstHundredAreDistinctAndAdjacentOnesFarApart) {
  std::set<std::tuple<int, int, int>> seen;
  for (int k = 0; k < 100; ++k) {
    const Rgb16 c = LabelColour(k);
    EXPECT_TRUE(seen.insert({c.r, c.g, c.b}).second) << k;
    EXPECT_GT(Distance(c, kUnlabelledColour), 10.0) << k;
    if (k > 0) {
      EXPECT_GT(Distance(c, LabelColour(k - 1)), 40.0) << k;
    }
  }
}

TEST(LabelColours, ColourByLabelSetsColoursAndIdsAndSurvivesPly) {
  PointCloud cloud(Eigen::Vector3d(500000.0, 4000000.0, 0.0));
  std::vector<int32_t> labels;
  for (int i = 0; i < 30; ++i) {
    cloud.AddGlobal(Eigen::Vector3d(500000.0 + 0.1 * i, 4000000.0 + 0.2 * i, 1.0));
    labels.push_back(i % 4 == 3 ? -1 : i % 5);
  }
  ASSERT_TRUE(ColourByLabel(cloud, labels).ok());
  ASSERT_EQ(cloud.colors().size(), 30u);
  for (size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(cloud.colors()[i], LabelColour(labels[i]));
    EXPECT_EQ(cloud.object_ids()[i], labels[i]);
  }
  asbuilt::testing::TempDir dir;
  const std::string path = dir.File("inliers.ply");
  ASSERT_TRUE(io::WritePointCloud(path, cloud).ok());
  auto read = io::ReadPointCloud(path);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  ASSERT_EQ(read->cloud.size(), 30u);
  ASSERT_TRUE(read->cloud.has_colors());
  ASSERT_TRUE(read->cloud.has_object_ids());
  for (size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(read->cloud.colors()[i], cloud.colors()[i]);
    EXPECT_EQ(read->cloud.object_ids()[i], labels[i]);
    EXPECT_LT((read->cloud.GlobalPosition(i) - cloud.GlobalPosition(i)).norm(), 1e-3);
  }
}

TEST(LabelColours, RefusesMismatchedSizesAndBadLabels) {
  PointCloud cloud;
  cloud.AddGlobal(Eigen::Vector3d::Zero());
  cloud.AddGlobal(Eigen::Vector3d::Ones());
  const std::vector<int32_t> one{0};
  Status s = ColourByLabel(cloud, one);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(s.error().message.find("1 labels for 2 points"), std::string::npos);
  const std::vector<int32_t> negative{0, -2};
  s = ColourByLabel(cloud, negative);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("point 1"), std::string::npos);
  EXPECT_FALSE(cloud.has_colors());  // untouched on error
}

}  // namespace
}  // namespace asbuilt::cad
