#include "core/reconstruction/view_selection.h"

#include <gtest/gtest.h>

#include "core/reconstruction/synthetic_model_test_util.h"

namespace asbuilt::reconstruction {
namespace {

TEST(ViewSelectionTest, NeighboursShareManyPointsAndDepthRangeCoversThem) {
  const ColmapModel model = testing::SyntheticFlight(0.0);
  ViewSelectionOptions options;
  options.max_sources = 3;
  const auto selected = SelectSourceViews(model, options);
  ASSERT_EQ(selected.size(), model.images.size());
  for (const auto& [id, views] : selected) {
    ASSERT_EQ(views.sources.size(), 3u) << id;
    for (uint32_t s : views.sources) EXPECT_NE(s, id);
    // 17-26 m up over ground within +-0.5 m (the obliques see farther).
    EXPECT_GT(views.min_depth, 5.0);
    EXPECT_LT(views.min_depth, 25.0);
    EXPECT_GT(views.max_depth, views.min_depth);
    EXPECT_LT(views.max_depth, 60.0);
  }
  // Image 6 (second row, second column) is surrounded: its best sources are
  // grid neighbours, not the far corners (1, 4, 9, 12 are >= 5.6 m away).
  for (uint32_t s : selected.at(6).sources) EXPECT_TRUE(s != 4 && s != 12) << s;
}

TEST(ViewSelectionTest, ViewsWithoutSharedPointsAreLeftOut) {
  ColmapModel model = testing::SyntheticFlight(0.0);
  ViewSelectionOptions options;
  options.min_shared_points = 1000000;
  EXPECT_TRUE(SelectSourceViews(model, options).empty());
  EXPECT_TRUE(SelectSourceViews(ColmapModel{}, {}).empty());
}

}  // namespace
}  // namespace asbuilt::reconstruction
