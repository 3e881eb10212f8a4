#include "core/cad/label_colours.h"

#include <array>
#include <cmath>
#include <string>

namespace asbuilt::cad {
namespace {

// Kelly's 22 colours of maximum contrast, less white, black and grey (grey
// marks unlabelled points), 8-bit sRGB.
constexpr std::array<std::array<uint8_t, 3>, 19> kKelly = {{
    {0xF3, 0xC3, 0x00}, {0x87, 0x56, 0x92}, {0xF3, 0x84, 0x00}, {0xA1, 0xCA, 0xF1}, {0xBE, 0x00, 0x32},
    {0xC2, 0xB2, 0x80}, {0x00, 0x88, 0x56}, {0xE6, 0x8F, 0xAC}, {0x00, 0x67, 0xA5},
    {0xF9, 0x93, 0x79}, {0x60, 0x4E, 0x97}, {0xF6, 0xA6, 0x00}, {0xB3, 0x44, 0x6C}, {0xDC, 0xD3, 0x00},
    {0x88, 0x2D, 0x17}, {0x8D, 0xB6, 0x00}, {0x65, 0x45, 0x22}, {0xE2, 0x58, 0x22}, {0x2B, 0x3D, 0x26},
}};

Rgb16 From8(uint8_t r, uint8_t g, uint8_t b) {
  return Rgb16{static_cast<uint16_t>(r * 257), static_cast<uint16_t>(g * 257), static_cast<uint16_t>(b * 257)};
}

// HSV with s = 0.75, v = 0.9 and the hue advanced by the golden angle, so
// neighbouring labels are far apart in hue.
Rgb16 GoldenHue(int32_t k) {
  const double hue = std::fmod(k * 137.50776405003785, 360.0) / 60.0;
  const double v = 0.9, s = 0.75, c = v * s;
  const double x = c * (1.0 - std::abs(std::fmod(hue, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0: r = c; g = x; break;
    case 1: r = x; g = c; break;
    case 2: g = c; b = x; break;
    case 3: g = x; b = c; break;
    case 4: r = x; b = c; break;
    default: r = c; b = x; break;
  }
  const double m = v - c;
  const auto q = [m](double t) { return static_cast<uint16_t>(std::lround((t + m) * 65535.0)); };
  return Rgb16{q(r), q(g), q(b)};
}

}  // namespace

Rgb16 LabelColour(int32_t label) {
  if (label < 0) return kUnlabelledColour;
  if (static_cast<size_t>(label) < kKelly.size()) {
    const auto& c = kKelly[static_cast<size_t>(label)];
    return From8(c[0], c[1], c[2]);
  }
  return GoldenHue(label);
}

Status ColourByLabel(PointCloud& cloud, std::span<const int32_t> labels) {
  if (labels.size() != cloud.size())
    return MakeError(ErrorCode::kInvalidArgument, "ColourByLabel: " + std::to_string(labels.size()) +
                                                      " labels for " + std::to_string(cloud.size()) + " points");
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] < -1)
      return MakeError(ErrorCode::kInvalidArgument, "ColourByLabel: label " + std::to_string(labels[i]) +
                                                        " at point " + std::to_string(i) + " (use -1 for none)");
  cloud.colors().resize(cloud.size());
  cloud.object_ids().assign(labels.begin(), labels.end());
  for (size_t i = 0; i < labels.size(); ++i) cloud.colors()[i] = LabelColour(labels[i]);
  return Status::Ok();
}

}  // namespace asbuilt::cad
