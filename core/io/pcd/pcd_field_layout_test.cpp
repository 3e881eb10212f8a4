#include "core/io/pcd/pcd_field_layout.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

PcdHeader Header(std::vector<PcdField> fields) {
  PcdHeader h;
  size_t offset = 0;
  for (auto& f : fields) {
    f.scalar_type = *PcdScalarType(f.type, f.size);
    f.offset = offset;
    offset += f.size * f.count;
  }
  h.fields = std::move(fields);
  h.point_size = offset;
  return h;
}

class PcdFieldLayoutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    asbuilt::testing::WriteFile(dir_.File("f.pcd"), "x");
    reader_ = FileReader::Open(dir_.File("f.pcd")).value();
  }
  asbuilt::testing::TempDir dir_;
  std::unique_ptr<FileReader> reader_;
};

TEST_F(PcdFieldLayoutTest, MapsKnownFieldsSkipsPaddingAndSplitsCounts) {
  const PcdHeader h = Header({{"x", 'F', 4, 1}, {"y", 'F', 4, 1}, {"z", 'F', 4, 1}, {"_", 'U', 1, 4},
                              {"rgba", 'U', 4, 1}, {"normal_x", 'F', 4, 1}, {"normal_y", 'F', 4, 1},
                              {"normal_z", 'F', 4, 1}, {"moment", 'F', 4, 3}, {"fpfh", 'F', 4, 33},
                              {"label", 'U', 4, 1}, {"ring", 'U', 2, 1}});
  auto layout = MakePcdLayout(h, *reader_);
  ASSERT_TRUE(layout.ok()) << layout.error().message;
  std::vector<std::string> extras;
  for (const auto& s : layout->slots) {
    if (s.field.target == PointTarget::kExtra) extras.push_back(s.field.extra_name);
  }
  EXPECT_EQ(extras, (std::vector<std::string>{"moment_0", "moment_1", "moment_2", "ring"}));
  EXPECT_EQ(layout->slots[3].field.target, PointTarget::kPackedRgb);
  EXPECT_EQ(layout->slots[3].record_offset, 16u);
  EXPECT_EQ(layout->slots[3].value_index, 7u);  // after x y z and 4 padding values
  EXPECT_EQ(layout->slots[8].record_offset, 32u + 4);  // moment_1
  ASSERT_EQ(layout->warnings.size(), 1u);
  EXPECT_NE(layout->warnings[0].find("fpfh"), std::string::npos);
}

TEST_F(PcdFieldLayoutTest, WideRgbAndPartialNormalsAreExtras) {
  const PcdHeader h = Header({{"x", 'F', 8, 1}, {"y", 'F', 8, 1}, {"z", 'F', 8, 1}, {"rgb", 'U', 2, 1},
                              {"normal_x", 'F', 4, 1}});
  auto layout = MakePcdLayout(h, *reader_);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->slots[3].field.target, PointTarget::kExtra);
  EXPECT_EQ(layout->slots[4].field.target, PointTarget::kExtra);
  EXPECT_EQ(layout->slots[4].field.extra_name, "normal_x");
}

TEST_F(PcdFieldLayoutTest, CoordinatesMustBeSingleAndPresent) {
  auto missing = MakePcdLayout(Header({{"x", 'F', 4, 1}, {"y", 'F', 4, 1}}), *reader_);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no 'z' field"), std::string::npos);
  auto counted = MakePcdLayout(Header({{"x", 'F', 4, 3}, {"y", 'F', 4, 1}, {"z", 'F', 4, 1}}), *reader_);
  ASSERT_FALSE(counted.ok());
  EXPECT_NE(counted.error().message.find("COUNT 3"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::io
