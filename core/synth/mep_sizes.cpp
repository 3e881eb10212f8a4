#include "core/synth/mep_sizes.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "core/catalog/fitting_dimensions.h"
#include "core/catalog/pipe_catalog.h"

namespace asbuilt::synth {

namespace {

std::vector<MepSize> BuildPipeSizes() {
  std::vector<MepSize> sizes;
  const catalog::PipeCatalog& catalog = catalog::DefaultPipeCatalog();
  for (const char* nominal : {"NPS 2", "NPS 2 1/2", "NPS 3", "NPS 4", "NPS 5", "NPS 6", "NPS 8"}) {
    const catalog::PipeSize* size = catalog.FindNominal(nominal, catalog::kAsmeB3610);
    if (!size) continue;
    const auto fitting = catalog::ButtWeldFittingFor(size->outside_diameter_m);
    MepSize s;
    s.section.shape = bim::SectionShape::kRound;
    s.section.radius = 0.5 * size->outside_diameter_m;
    s.nominal = size->nominal;
    s.nominal_diameter_m = size->nominal_size_m;
    s.elbow_radius = fitting ? fitting->lr_elbow_radius_m : 1.5 * size->nominal_size_m;
    s.tee_centre_to_end = fitting ? fitting->tee_centre_to_end_m : 0.02 + 0.72 * size->outside_diameter_m;
    sizes.push_back(s);
  }
  return sizes;
}

std::vector<MepSize> BuildDuctSizes() {
  std::vector<MepSize> sizes;
  const int mm[][2] = {{300, 200}, {400, 200}, {400, 250}, {500, 300}, {600, 300}, {600, 400}, {800, 400}};
  for (const auto& wh : mm) {
    MepSize s;
    s.section.shape = bim::SectionShape::kRectangular;
    s.section.width = wh[0] * 1e-3;
    s.section.height = wh[1] * 1e-3;
    char text[32];
    std::snprintf(text, sizeof text, "%dx%d", wh[0], wh[1]);
    s.nominal = text;
    s.nominal_diameter_m = std::numeric_limits<double>::quiet_NaN();
    sizes.push_back(s);
  }
  return sizes;
}

}  // namespace

const std::vector<MepSize>& MepPipeSizes() {
  static const std::vector<MepSize> sizes = BuildPipeSizes();
  return sizes;
}

const std::vector<MepSize>& MepDuctSizes() {
  static const std::vector<MepSize> sizes = BuildDuctSizes();
  return sizes;
}

double ConcentricReducerLength(const MepSize& large, const MepSize& small) {
  return 0.05 + std::max(large.section.radius, small.section.radius);
}

}  // namespace asbuilt::synth
