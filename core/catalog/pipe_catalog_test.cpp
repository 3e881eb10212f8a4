#include "core/catalog/pipe_catalog.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace asbuilt::catalog {
namespace {

TEST(PipeCatalog, DefaultHoldsBothStandardsCompletely) {
  const PipeCatalog& c = DefaultPipeCatalog();
  EXPECT_EQ(c.OfStandard(kAsmeB3610).size(), 36u);  // NPS 1/8 .. 48
  EXPECT_EQ(c.OfStandard(kEn10220).size(), 27u);    // DN6 .. DN1200
  EXPECT_EQ(c.size(), 63u);
}

TEST(PipeCatalog, AsmeOutsideDiametersMatchB3610) {
  const PipeCatalog& c = DefaultPipeCatalog();
  const std::pair<const char*, double> expected[] = {
      {"NPS 1/8", 10.3},  {"NPS 1/2", 21.3},  {"NPS 1", 33.4},   {"NPS 1 1/4", 42.2},
      {"NPS 2", 60.3},    {"NPS 2 1/2", 73.0}, {"NPS 3", 88.9},  {"NPS 4", 114.3},
      {"NPS 6", 168.3},   {"NPS 8", 219.1},   {"NPS 10", 273.1}, {"NPS 12", 323.9},
      {"NPS 14", 355.6},  {"NPS 18", 457.0},  {"NPS 24", 610.0}, {"NPS 36", 914.0},
      {"NPS 48", 1219.0}};
  for (const auto& [nominal, od_mm] : expected) {
    const PipeSize* s = c.FindNominal(nominal, kAsmeB3610);
    ASSERT_NE(s, nullptr) << nominal;
    EXPECT_NEAR(s->outside_diameter_m, od_mm * 1e-3, 1e-9) << nominal;
  }
  // Nominal size in inches, as the elbow radius needs it.
  EXPECT_NEAR(c.FindNominal("NPS 6")->nominal_size_m, 6 * 0.0254, 1e-12);
  EXPECT_NEAR(c.FindNominal("NPS 1/8")->nominal_size_m, 0.125 * 0.0254, 1e-12);
}

TEST(PipeCatalog, EnOutsideDiametersMatchEn10220Series1) {
  const PipeCatalog& c = DefaultPipeCatalog();
  const std::pair<const char*, double> expected[] = {
      {"DN6", 10.2},    {"DN15", 21.3},   {"DN20", 26.9},   {"DN25", 33.7},  {"DN65", 76.1},
      {"DN100", 114.3}, {"DN125", 139.7}, {"DN150", 168.3}, {"DN250", 273.0}, {"DN1200", 1219.0}};
  for (const auto& [nominal, od_mm] : expected) {
    const PipeSize* s = c.FindNominal(nominal);
    ASSERT_NE(s, nullptr) << nominal;
    EXPECT_EQ(s->standard, kEn10220);
    EXPECT_NEAR(s->outside_diameter_m, od_mm * 1e-3, 1e-9) << nominal;
  }
  EXPECT_NEAR(c.FindNominal("DN150")->nominal_size_m, 0.150, 1e-12);
}

TEST(PipeCatalog, LookupIgnoresCaseSpacesAndHyphens) {
  const PipeCatalog& c = DefaultPipeCatalog();
  const PipeSize* a = c.FindNominal("nps 1-1/4");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->nominal, "NPS 1 1/4");
  ASSERT_NE(c.FindNominal("dn 150"), nullptr);
  EXPECT_EQ(c.FindNominal("dn 150")->nominal, "DN150");
  EXPECT_EQ(c.FindNominal("NPS 7"), nullptr);
  EXPECT_EQ(c.FindNominal(""), nullptr);
  EXPECT_EQ(c.FindNominal("DN150", kAsmeB3610), nullptr);  // wrong standard
}

TEST(PipeCatalog, NearestByOutsideDiameter) {
  const PipeCatalog& c = DefaultPipeCatalog();
  // 170 mm: NPS 6 / DN150 (168.3) are nearest; ties by standard name.
  const PipeSize* s = c.NearestByOutsideDiameter(0.170);
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->outside_diameter_m, 0.1683, 1e-9);
  EXPECT_EQ(s->standard, kAsmeB3610);
  // 75 mm: EN has 76.1, ASME 73.0.
  EXPECT_EQ(c.NearestByOutsideDiameter(0.075)->nominal, "DN65");
  EXPECT_EQ(c.NearestByOutsideDiameter(0.075, kAsmeB3610)->nominal, "NPS 2 1/2");
  // Beyond the table ends.
  EXPECT_EQ(c.NearestByOutsideDiameter(5.0, kAsmeB3610)->nominal, "NPS 48");
  EXPECT_EQ(c.NearestByOutsideDiameter(0.001, kEn10220)->nominal, "DN6");
  EXPECT_EQ(c.NearestByOutsideDiameter(std::numeric_limits<double>::quiet_NaN()), nullptr);
  EXPECT_EQ(c.NearestByOutsideDiameter(0.1, "ISO 9999"), nullptr);
  EXPECT_EQ(PipeCatalog().NearestByOutsideDiameter(0.1), nullptr);
}

TEST(PipeCatalog, SizesAscendByOutsideDiameter) {
  const auto sizes = DefaultPipeCatalog().sizes();
  for (size_t i = 1; i < sizes.size(); ++i) {
    EXPECT_LE(sizes[i - 1].outside_diameter_m, sizes[i].outside_diameter_m) << i;
  }
  for (const std::string_view standard : {kAsmeB3610, kEn10220}) {
    const auto of = DefaultPipeCatalog().OfStandard(standard);
    for (size_t i = 1; i < of.size(); ++i) {
      EXPECT_LT(of[i - 1].outside_diameter_m, of[i].outside_diameter_m) << standard << i;
      EXPECT_LT(of[i - 1].nominal_size_m, of[i].nominal_size_m) << standard << i;
      // Outside diameter grows with the nominal size and stays near it.
      EXPECT_GT(of[i].outside_diameter_m, 0.9 * of[i].nominal_size_m);
    }
  }
}

TEST(PipeCatalog, CreateRejectsBadEntries) {
  auto bad_od = PipeCatalog::Create({{"X", "A1", -1.0, 0.0}});
  ASSERT_FALSE(bad_od.ok());
  EXPECT_EQ(bad_od.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(bad_od.error().message.find("outside_diameter_m"), std::string::npos);

  auto nan_od = PipeCatalog::Create({{"X", "A1", std::nan(""), 0.0}});
  ASSERT_FALSE(nan_od.ok());
  EXPECT_EQ(nan_od.error().code, ErrorCode::kInvalidArgument);

  auto dup = PipeCatalog::Create({{"X", "A 1", 0.1, 0.1}, {"X", "a1", 0.2, 0.1}});
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.error().message.find("duplicate"), std::string::npos);

  auto no_name = PipeCatalog::Create({{"X", " - ", 0.1, 0.1}});
  ASSERT_FALSE(no_name.ok());
  EXPECT_NE(no_name.error().message.find("nominal"), std::string::npos);

  auto no_std = PipeCatalog::Create({{"", "A1", 0.1, 0.1}});
  ASSERT_FALSE(no_std.ok());
  EXPECT_NE(no_std.error().message.find("standard"), std::string::npos);
}

TEST(PipeCatalog, SiteCatalogIsSortedAndSearchable) {
  auto site = PipeCatalog::Create({{"SITE", "B", 0.2, 0.2}, {"SITE", "A", 0.1, 0.1}});
  ASSERT_TRUE(site.ok());
  ASSERT_EQ(site->size(), 2u);
  EXPECT_EQ(site->sizes()[0].nominal, "A");
  EXPECT_EQ(site->NearestByOutsideDiameter(0.16)->nominal, "B");
  EXPECT_EQ(site->FindNominal("b")->outside_diameter_m, 0.2);
}

}  // namespace
}  // namespace asbuilt::catalog
