// Surface materials: laser reflectance (for intensity and dropout) and the
// colour a photogrammetric model would give the surface.
#pragma once

#include <string>
#include <string_view>

#include "core/cloud/point_cloud.h"

namespace asbuilt::synth {

struct Material {
  std::string name;
  double reflectance = 0.5;  // diffuse reflectance at the scanner wavelength, (0, 1]
  Rgb16 color;               // 16-bit RGB
};

// The materials the scene builders use: "concrete", "painted_steel",
// "galvanised_steel", "insulation_jacket", "pvc", "rebar_steel", "soil",
// "plaster". Unknown names give a grey 0.5 material of that name.
Material StandardMaterial(std::string_view name);

}  // namespace asbuilt::synth
