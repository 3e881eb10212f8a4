#include "core/synth/material.h"

namespace asbuilt::synth {

namespace {
Rgb16 Rgb8(int r, int g, int b) {
  return {static_cast<uint16_t>(r * 257), static_cast<uint16_t>(g * 257), static_cast<uint16_t>(b * 257)};
}
}  // namespace

Material StandardMaterial(std::string_view name) {
  // Reflectances at ~1.5 um (phase-based scanners), roughly: fresh concrete
  // 0.5, painted steel 0.3, aluminium jacketing 0.8, soil 0.25.
  struct Row { const char* name; double reflectance; int r, g, b; };
  static const Row rows[] = {
      {"concrete", 0.50, 170, 168, 160},       {"painted_steel", 0.30, 60, 90, 150},
      {"galvanised_steel", 0.60, 180, 185, 190}, {"insulation_jacket", 0.80, 210, 212, 215},
      {"pvc", 0.40, 90, 90, 95},               {"rebar_steel", 0.20, 120, 70, 50},
      {"soil", 0.25, 120, 100, 75},            {"plaster", 0.70, 225, 220, 205},
      {"yellow_paint", 0.55, 220, 180, 40},
  };
  for (const auto& row : rows) {
    if (name == row.name) return {row.name, row.reflectance, Rgb8(row.r, row.g, row.b)};
  }
  return {std::string(name), 0.5, Rgb8(128, 128, 128)};
}

}  // namespace asbuilt::synth
