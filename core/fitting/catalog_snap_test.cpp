#include "core/fitting/catalog_snap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace asbuilt {
namespace {

using catalog::DefaultPipeCatalog;
using catalog::PipeCatalog;
using catalog::PipeSize;

TEST(CatalogSnap, EveryAsmeSizeFromHalfInchTo24SnapsBackUnderFitNoise) {
  // A fitted radius within 0.5 mm (1 mm on the OD) of the truth, as the
  // accuracy goal promises, must give back the same nominal size even with
  // EN 10220 sizes interleaved (closest: NPS 2 1/2 73.0 vs DN65 76.1 mm).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> err(-0.0005, 0.0005);
  int checked = 0;
  for (const auto& size : DefaultPipeCatalog().OfStandard(catalog::kAsmeB3610)) {
    if (size.nominal_size_m < 0.5 * 0.0254 - 1e-9 || size.nominal_size_m > 24 * 0.0254 + 1e-9) continue;
    for (int k = 0; k < 20; ++k) {
      const double radius = 0.5 * size.outside_diameter_m + err(rng);
      auto r = SnapToCatalog(radius);
      ASSERT_TRUE(r.ok()) << r.error().ToString();
      ASSERT_TRUE(r->snapped()) << size.nominal;
      EXPECT_EQ(r->size->nominal, size.nominal);
      EXPECT_EQ(r->size->standard, catalog::kAsmeB3610);
      EXPECT_NEAR(r->difference_m, 2 * radius - size.outside_diameter_m, 1e-12);
      EXPECT_NEAR(r->fitted_outside_diameter_m, 2 * radius, 1e-15);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 21);  // 1/2 3/4 1 1 1/4 1 1/2 2 2 1/2 3 3 1/2 4 5 6 8 10 12 14 16 18 20 22 24
}

TEST(CatalogSnap, SameOutsideDiameterInTwoStandardsIsDecidedByTheDocumentedOrder) {
  auto r = SnapToCatalog(0.16830 / 2);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->snapped());
  EXPECT_EQ(r->size->nominal, "NPS 6");  // ASME before EN by default
  ASSERT_EQ(r->alternatives.size(), 1u);
  EXPECT_EQ(r->alternatives[0].nominal, "DN150");

  // A 0.1 mm difference is below the ambiguity margin: still a tie.
  r = SnapToCatalog(0.16835 / 2);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "NPS 6");

  // NPS 1 (33.4 mm) and DN25 (33.7 mm) are closer than a scan resolves: a
  // fit of 33.6 mm is nearer DN25 but within the margin, so ASME decides.
  r = SnapToCatalog(0.0336 / 2);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "NPS 1");
  ASSERT_EQ(r->alternatives.size(), 1u);
  EXPECT_EQ(r->alternatives[0].nominal, "DN25");
  SnapOptions en_only;
  en_only.standards = {std::string(catalog::kEn10220)};
  r = SnapToCatalog(0.0336 / 2, en_only);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "DN25");

  // The caller's order of standards overrides the built-in one.
  SnapOptions en_first;
  en_first.standards = {std::string(catalog::kEn10220), std::string(catalog::kAsmeB3610)};
  r = SnapToCatalog(0.16830 / 2, en_first);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "DN150");
  EXPECT_EQ(r->alternatives.at(0).nominal, "NPS 6");

  // Outside the margin the nearer size wins whatever its standard:
  // NPS 10 is 273.1 mm, DN250 273.0 mm; with no margin 273.01 is DN250.
  SnapOptions exact;
  exact.ambiguity_margin_m = 0.0;
  r = SnapToCatalog(0.27301 / 2, exact);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "DN250");
  EXPECT_TRUE(r->alternatives.empty());
}

TEST(CatalogSnap, NothingWithinToleranceIsUnsnapped) {
  // 0.400 m OD: nearest sizes are 406.4 (NPS 16 / DN400) and 355.6 mm.
  auto r = SnapToCatalog(0.200);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->snapped());
  EXPECT_DOUBLE_EQ(r->fitted_radius_m, 0.2);
  EXPECT_EQ(r->difference_m, 0.0);

  SnapOptions wide;
  wide.tolerance_m = 0.007;
  r = SnapToCatalog(0.200, wide);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->snapped());
  EXPECT_EQ(r->size->nominal, "NPS 16");
  EXPECT_NEAR(r->difference_m, -0.0064, 1e-12);
}

TEST(CatalogSnap, StandardsLimitTheCandidates) {
  // NPS 2 1/2 (73.0 mm) exists only in ASME; EN's nearest is DN65 at 76.1 mm.
  SnapOptions en;
  en.standards = {std::string(catalog::kEn10220)};
  auto r = SnapToCatalog(0.0730 / 2, en);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->snapped());
  EXPECT_EQ(r->size->nominal, "DN65");
  EXPECT_NEAR(r->difference_m, -0.0031, 1e-12);
  en.tolerance_m = 0.002;
  r = SnapToCatalog(0.0730 / 2, en);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->snapped());
}

TEST(CatalogSnap, SiteCatalogIsPreferredAndCanBeTheOnlyOne) {
  auto site = PipeCatalog::Create({{"SITE P&ID", "150-CS", 0.1683, 0.150},
                                   {"SITE P&ID", "80-CS", 0.0889, 0.080}});
  ASSERT_TRUE(site.ok()) << site.error().ToString();
  SnapOptions o;
  o.site_catalog = &*site;
  auto r = SnapToCatalog(0.1683 / 2, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "150-CS");
  EXPECT_TRUE(r->from_site_catalog);
  EXPECT_EQ(r->alternatives.size(), 2u);  // NPS 6, DN150

  // Not a site size: the default catalog still answers...
  r = SnapToCatalog(0.1143 / 2, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "NPS 4");
  EXPECT_FALSE(r->from_site_catalog);
  // ...unless only the site catalog may be used.
  o.site_catalog_only = true;
  r = SnapToCatalog(0.1143 / 2, o);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->snapped());
  r = SnapToCatalog(0.0890 / 2, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size->nominal, "80-CS");
  EXPECT_NEAR(r->difference_m, 0.0001, 1e-12);
}

TEST(CatalogSnap, AbsurdInputIsInvalidArgumentNamingTheField) {
  auto expect_invalid = [](double radius, const SnapOptions& o, const std::string& field) {
    auto r = SnapToCatalog(radius, o);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  expect_invalid(std::nan(""), {}, "fitted_radius_m");
  expect_invalid(-0.05, {}, "fitted_radius_m");
  expect_invalid(0.0, {}, "fitted_radius_m");
  expect_invalid(INFINITY, {}, "fitted_radius_m");
  SnapOptions o;
  o.tolerance_m = 0.0;
  expect_invalid(0.05, o, "snap_tolerance");
  o.tolerance_m = 1.5;
  expect_invalid(0.05, o, "snap_tolerance");
  o = {};
  o.ambiguity_margin_m = 0.01;
  expect_invalid(0.05, o, "ambiguity_margin_m");
  o = {};
  o.site_catalog_only = true;
  expect_invalid(0.05, o, "site_catalog_only");
  o = {};
  o.standards = {""};
  expect_invalid(0.05, o, "standards");
  o.standards = {"ISO 4200"};
  expect_invalid(0.05, o, "standards");
}

}  // namespace
}  // namespace asbuilt
