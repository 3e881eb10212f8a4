#include "core/catalog/pipe_catalog.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <utility>

namespace asbuilt::catalog {

namespace {

constexpr double kMetresPerInch = 0.0254;

struct NpsRow {
  const char* nominal;  // after "NPS "
  double inches;
  double outside_diameter_mm;
};

// ASME B36.10M-2018 Table 1 outside diameters (B36.19M uses the same ones).
// The standard rounds to 0.1 mm below NPS 18 and to 1 mm from NPS 18 up.
constexpr NpsRow kAsmeRows[] = {
    {"1/8", 0.125, 10.3},  {"1/4", 0.25, 13.7},    {"3/8", 0.375, 17.1}, {"1/2", 0.5, 21.3},
    {"3/4", 0.75, 26.7},   {"1", 1.0, 33.4},       {"1 1/4", 1.25, 42.2}, {"1 1/2", 1.5, 48.3},
    {"2", 2.0, 60.3},      {"2 1/2", 2.5, 73.0},   {"3", 3.0, 88.9},      {"3 1/2", 3.5, 101.6},
    {"4", 4.0, 114.3},     {"5", 5.0, 141.3},      {"6", 6.0, 168.3},     {"8", 8.0, 219.1},
    {"10", 10.0, 273.1},   {"12", 12.0, 323.9},    {"14", 14.0, 355.6},   {"16", 16.0, 406.4},
    {"18", 18.0, 457.0},   {"20", 20.0, 508.0},    {"22", 22.0, 559.0},   {"24", 24.0, 610.0},
    {"26", 26.0, 660.0},   {"28", 28.0, 711.0},    {"30", 30.0, 762.0},   {"32", 32.0, 813.0},
    {"34", 34.0, 864.0},   {"36", 36.0, 914.0},    {"38", 38.0, 965.0},   {"40", 40.0, 1016.0},
    {"42", 42.0, 1067.0},  {"44", 44.0, 1118.0},   {"46", 46.0, 1168.0},  {"48", 48.0, 1219.0},
};

struct DnRow {
  int dn;
  double outside_diameter_mm;
};

// EN 10220:2002 series 1 (the sizes with standardised fittings), by DN.
constexpr DnRow kEnRows[] = {
    {6, 10.2},    {8, 13.5},    {10, 17.2},   {15, 21.3},   {20, 26.9},   {25, 33.7},
    {32, 42.4},   {40, 48.3},   {50, 60.3},   {65, 76.1},   {80, 88.9},   {100, 114.3},
    {125, 139.7}, {150, 168.3}, {200, 219.1}, {250, 273.0}, {300, 323.9}, {350, 355.6},
    {400, 406.4}, {450, 457.0}, {500, 508.0}, {600, 610.0}, {700, 711.0}, {800, 813.0},
    {900, 914.0}, {1000, 1016.0}, {1200, 1219.0},
};

std::vector<PipeSize> DefaultSizes() {
  std::vector<PipeSize> sizes;
  for (const auto& row : kAsmeRows) {
    sizes.push_back({std::string(kAsmeB3610), std::string("NPS ") + row.nominal,
                     row.outside_diameter_mm * 1e-3, row.inches * kMetresPerInch});
  }
  for (const auto& row : kEnRows) {
    sizes.push_back({std::string(kEn10220), "DN" + std::to_string(row.dn),
                     row.outside_diameter_mm * 1e-3, row.dn * 1e-3});
  }
  return sizes;
}

bool SizeLess(const PipeSize& a, const PipeSize& b) {
  if (a.outside_diameter_m != b.outside_diameter_m) {
    return a.outside_diameter_m < b.outside_diameter_m;
  }
  return a.standard < b.standard;
}

bool Matches(const PipeSize& size, std::string_view standard) {
  return standard.empty() || size.standard == standard;
}

}  // namespace

std::string NormalizeNominal(std::string_view nominal) {
  std::string key;
  key.reserve(nominal.size());
  for (char c : nominal) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '-') continue;
    key.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  }
  return key;
}

Result<PipeCatalog> PipeCatalog::Create(std::vector<PipeSize> sizes) {
  std::set<std::pair<std::string, std::string>> seen;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const PipeSize& s = sizes[i];
    const std::string where = "pipe catalog entry " + std::to_string(i) + " ('" + s.nominal + "')";
    if (s.standard.empty()) return MakeError(ErrorCode::kInvalidArgument, where + ": empty standard");
    if (NormalizeNominal(s.nominal).empty()) {
      return MakeError(ErrorCode::kInvalidArgument, where + ": empty nominal");
    }
    if (!std::isfinite(s.outside_diameter_m) || s.outside_diameter_m <= 0.0) {
      return MakeError(ErrorCode::kInvalidArgument,
                       where + ": outside_diameter_m must be finite and > 0");
    }
    if (!std::isfinite(s.nominal_size_m) || s.nominal_size_m < 0.0) {
      return MakeError(ErrorCode::kInvalidArgument,
                       where + ": nominal_size_m must be finite and >= 0");
    }
    if (!seen.emplace(s.standard, NormalizeNominal(s.nominal)).second) {
      return MakeError(ErrorCode::kInvalidArgument,
                       where + ": duplicate of an earlier " + s.standard + " entry");
    }
  }
  std::stable_sort(sizes.begin(), sizes.end(), SizeLess);
  PipeCatalog catalog;
  catalog.sizes_ = std::move(sizes);
  return catalog;
}

const PipeSize* PipeCatalog::FindNominal(std::string_view nominal,
                                         std::string_view standard) const {
  const std::string key = NormalizeNominal(nominal);
  if (key.empty()) return nullptr;
  for (const auto& s : sizes_) {
    if (Matches(s, standard) && NormalizeNominal(s.nominal) == key) return &s;
  }
  return nullptr;
}

const PipeSize* PipeCatalog::NearestByOutsideDiameter(double outside_diameter_m,
                                                      std::string_view standard) const {
  if (!std::isfinite(outside_diameter_m)) return nullptr;
  const PipeSize* best = nullptr;
  double best_error = 0.0;
  // Linear: catalogs hold tens of sizes, and a standard filter breaks the
  // contiguity a binary search would need.
  for (const auto& s : sizes_) {
    if (!Matches(s, standard)) continue;
    const double error = std::abs(s.outside_diameter_m - outside_diameter_m);
    if (best == nullptr || error < best_error) {
      best = &s;
      best_error = error;
    }
  }
  return best;
}

std::vector<PipeSize> PipeCatalog::OfStandard(std::string_view standard) const {
  std::vector<PipeSize> out;
  for (const auto& s : sizes_) {
    if (s.standard == standard) out.push_back(s);
  }
  return out;
}

const PipeCatalog& DefaultPipeCatalog() {
  static const PipeCatalog catalog = std::move(PipeCatalog::Create(DefaultSizes())).value();
  return catalog;
}

}  // namespace asbuilt::catalog
