#include "core/catalog/fitting_dimensions.h"

#include <cmath>
#include <string_view>

namespace asbuilt::catalog {
namespace {

struct Row {
  std::string_view nominal;
  double tee_c_mm;
};

// ASME B16.9 straight tees, centre-to-end C (mm).
constexpr Row kTees[] = {
    {"NPS 1/2", 25},   {"NPS 3/4", 29},   {"NPS 1", 38},     {"NPS 1 1/4", 48}, {"NPS 1 1/2", 57},
    {"NPS 2", 64},     {"NPS 2 1/2", 76}, {"NPS 3", 86},     {"NPS 3 1/2", 95}, {"NPS 4", 105},
    {"NPS 5", 124},    {"NPS 6", 143},    {"NPS 8", 178},    {"NPS 10", 216},   {"NPS 12", 254},
    {"NPS 14", 279},   {"NPS 16", 305},   {"NPS 18", 343},   {"NPS 20", 381},   {"NPS 22", 419},
    {"NPS 24", 432},   {"NPS 26", 495},   {"NPS 28", 521},   {"NPS 30", 559},   {"NPS 32", 597},
    {"NPS 34", 635},   {"NPS 36", 673},   {"NPS 42", 762},   {"NPS 48", 889},
};

}  // namespace

std::optional<ButtWeldFitting> ButtWeldFittingFor(double outside_diameter_m) {
  if (!std::isfinite(outside_diameter_m) || !(outside_diameter_m > 0.0)) return std::nullopt;
  const PipeCatalog& catalog = DefaultPipeCatalog();
  const PipeSize* best = nullptr;
  double tee = 0.0;
  for (const Row& row : kTees) {
    const PipeSize* size = catalog.FindNominal(row.nominal, kAsmeB3610);
    if (size == nullptr) continue;
    if (best == nullptr || std::abs(size->outside_diameter_m - outside_diameter_m) <
                               std::abs(best->outside_diameter_m - outside_diameter_m)) {
      best = size;
      tee = row.tee_c_mm * 1e-3;
    }
  }
  if (best == nullptr || std::abs(best->outside_diameter_m - outside_diameter_m) > 0.1 * outside_diameter_m) {
    return std::nullopt;
  }
  // A: 1.5 x NPS, except NPS 1/2 (38 mm).
  const double elbow = best->nominal == "NPS 1/2" ? 0.038 : 1.5 * best->nominal_size_m;
  return ButtWeldFitting{best, tee, elbow};
}

}  // namespace asbuilt::catalog
