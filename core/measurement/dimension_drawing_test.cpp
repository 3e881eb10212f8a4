#include "core/measurement/dimension_drawing.h"

#include <gtest/gtest.h>

#include "core/measurement/component_measurement.h"
#include "core/measurement/measurement_test_scenes.h"
#include "tests/support/test_support.h"

namespace asbuilt {
namespace {

TEST(DimensionDrawing, WritesSvgAndPngOfTheWireframe) {
  asbuilt::testing::TempDir tmp;
  auto m = MeasureComponentCloud(
      measurement_testing::SampleBox({2.0, 1.0, 0.6}, {true, true, true, true, false, true}, 0.02, 0.002, 1),
      std::nullopt, {});
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  DrawingInfo info;
  info.title = "box without a bottom";
  info.notes = {"design: 3 passed, 0 failed"};
  const std::string svg = tmp.File("d.svg"), png = tmp.File("d.png");
  ASSERT_TRUE(WriteDimensionDrawing(m->tree, m->dimensions, info, svg, png).ok());
  const std::string svg_text = asbuilt::testing::ReadFile(svg);
  EXPECT_NE(svg_text.find("<svg"), std::string::npos);
  EXPECT_GT(svg_text.size(), 5000u);
  const std::string png_bytes = asbuilt::testing::ReadFile(png);
  ASSERT_GT(png_bytes.size(), 8u);
  EXPECT_EQ(png_bytes.substr(1, 3), "PNG");
  // A tree without edges has nothing to draw; an unwritable path names itself.
  EXPECT_EQ(WriteDimensionDrawing(MeasurementTree(), {}, info, svg, png).error().code, ErrorCode::kDegenerate);
  auto bad = WriteDimensionDrawing(m->tree, m->dimensions, info, "/nonexistent/dir/d.svg", png);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kIoError);
  EXPECT_NE(bad.error().message.find("/nonexistent/dir/d.svg"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt
