#include "core/catalog/fitting_dimensions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace asbuilt::catalog {
namespace {

TEST(FittingDimensions, TableValuesForMeasuredDiameters) {
  auto nps4 = ButtWeldFittingFor(0.1143);
  ASSERT_TRUE(nps4.has_value());
  EXPECT_EQ(nps4->size->nominal, "NPS 4");
  EXPECT_NEAR(nps4->tee_centre_to_end_m, 0.105, 1e-12);
  EXPECT_NEAR(nps4->lr_elbow_radius_m, 0.1524, 1e-9);
  // A fitted diameter a few mm off still finds its size.
  auto nps12 = ButtWeldFittingFor(0.3239 + 0.004);
  ASSERT_TRUE(nps12.has_value());
  EXPECT_NEAR(nps12->tee_centre_to_end_m, 0.254, 1e-12);
  EXPECT_NEAR(nps12->lr_elbow_radius_m, 0.4572, 1e-9);
  EXPECT_NEAR(ButtWeldFittingFor(0.0213)->lr_elbow_radius_m, 0.038, 1e-12);  // NPS 1/2
  // DN 150 (168.3 mm in EN 10220 too) takes the NPS 6 fitting.
  EXPECT_NEAR(ButtWeldFittingFor(0.1683)->tee_centre_to_end_m, 0.143, 1e-12);
}

TEST(FittingDimensions, NoFittingForDiametersOutsideTheTable) {
  EXPECT_FALSE(ButtWeldFittingFor(0.005).has_value());  // below NPS 1/2 by far
  EXPECT_FALSE(ButtWeldFittingFor(3.0).has_value());    // beyond NPS 48
  EXPECT_FALSE(ButtWeldFittingFor(NAN).has_value());
  EXPECT_FALSE(ButtWeldFittingFor(-0.1).has_value());
  // Between NPS 42 (1.0668 m) and 48 (1.2192 m): the nearer one.
  ASSERT_TRUE(ButtWeldFittingFor(1.15).has_value());
  EXPECT_EQ(ButtWeldFittingFor(1.15)->size->nominal, "NPS 48");
}

}  // namespace
}  // namespace asbuilt::catalog
