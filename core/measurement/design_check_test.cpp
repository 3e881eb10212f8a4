#include "core/measurement/design_check.h"

#include <gtest/gtest.h>

namespace asbuilt {
namespace {

std::vector<Dimension> Measured() {
  std::vector<Dimension> m;
  auto add = [&](std::string name, DimensionKind kind, double value, bool open = false, bool opposite = true) {
    Dimension d;
    d.name = std::move(name);
    d.kind = kind;
    d.value = value;
    d.open = open;
    d.opposite = opposite;
    m.push_back(d);
  };
  add("edge {0,1}", DimensionKind::kEdgeLength, 21.512);
  add("edge {0,2}", DimensionKind::kEdgeLength, 21.470, true);  // open: never matched by value
  add("edge {1,3}", DimensionKind::kEdgeLength, 1.504);
  add("faces 1|2", DimensionKind::kFaceDistance, 2.497);
  add("faces 5|6", DimensionKind::kFaceDistance, 1.40, false, false);  // same direction: a step
  add("angle {3,5}", DimensionKind::kAngle, 270.4);
  return m;
}

TEST(DesignCheck, DefaultTableIsPciMnl135) {
  const ToleranceTable t = DefaultPrecastTolerances();
  EXPECT_NE(t.standard.find("PCI MNL-135"), std::string::npos);
  EXPECT_NEAR(ToleranceFor(t, DimensionKind::kEdgeLength, 21.5)->plus, 0.01905, 1e-6);  // 3/4 in
  EXPECT_NEAR(ToleranceFor(t, DimensionKind::kFaceDistance, 2.5)->minus, 0.00635, 1e-6);  // 1/4 in
  EXPECT_NEAR(ToleranceFor(t, DimensionKind::kAngle, 90)->plus, 0.597, 0.001);
  EXPECT_TRUE(ValidateToleranceTable(t).ok());
  ToleranceTable bad = t;
  bad.rules[0].plus = bad.rules[0].minus = 0.0;
  EXPECT_NE(ValidateToleranceTable(bad).error().message.find("rules[0]"), std::string::npos);
}

TEST(DesignCheck, MatchesByValueOrNameAndJudgesAgainstTheTolerances) {
  auto design = ParseDesignDimensions(R"({"component": "BC-1", "dimensions": [
      {"name": "length", "nominal": 21.5},
      {"name": "width", "kind": "face_distance", "nominal": 2.5},
      {"name": "ledge height", "nominal": 1.5, "plus": 0.003, "minus": 0.003},
      {"name": "re-entrant", "kind": "angle", "nominal": 270, "measured": "angle {3,5}"},
      {"name": "stem", "kind": "face_distance", "nominal": 1.4}]})",
                                      "design.json");
  ASSERT_TRUE(design.ok()) << design.error().ToString();
  EXPECT_EQ(design->component, "BC-1");
  const auto checks = CheckAgainstDesign(Measured(), *design, DefaultPrecastTolerances());
  ASSERT_EQ(checks.size(), 5u);
  EXPECT_EQ(checks[0].measured_name, "edge {0,1}");  // the open edge is no candidate
  EXPECT_NEAR(checks[0].deviation, 0.012, 1e-9);
  EXPECT_TRUE(checks[0].pass);
  EXPECT_TRUE(checks[1].pass);  // -3 mm of +-6.35
  EXPECT_FALSE(checks[2].pass);  // +4 mm of +-3
  EXPECT_TRUE(checks[2].found);
  EXPECT_EQ(checks[3].measured_name, "angle {3,5}");
  EXPECT_TRUE(checks[3].pass);  // 0.4 of 0.6 degrees
  EXPECT_FALSE(checks[4].found);  // the 1.40 step faces the same way: not a thickness
  EXPECT_FALSE(checks[4].pass);
}

TEST(DesignCheck, MalformedDesignsNameTheFault) {
  auto syntax = ParseDesignDimensions("{\"dimensions\": [", "d.json");
  ASSERT_FALSE(syntax.ok());
  EXPECT_EQ(syntax.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(syntax.error().message.find("d.json: byte"), std::string::npos);
  auto nominal = ParseDesignDimensions(R"({"dimensions": [{"name": "a", "nominal": 1}, {"name": "b", "nominal": -2}]})", "d.json");
  ASSERT_FALSE(nominal.ok());
  EXPECT_NE(nominal.error().message.find("dimensions[1]: nominal"), std::string::npos);
  auto kind = ParseDesignDimensions(R"({"dimensions": [{"name": "a", "kind": "volume", "nominal": 1}]})", "d.json");
  EXPECT_NE(kind.error().message.find("volume"), std::string::npos);
  EXPECT_FALSE(ParseDesignDimensions(R"({"dimensions": []})", "d.json").ok());
  EXPECT_FALSE(ParseDesignDimensions(R"([1, 2])", "d.json").ok());
  EXPECT_FALSE(ParseDesignDimensions(R"({"dimensions": [{"nominal": 1}]})", "d.json").ok());
}

}  // namespace
}  // namespace asbuilt
