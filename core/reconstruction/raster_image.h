// Images in memory for the multi-view stereo: 8-bit RGB as decoded, and a
// float grey image with bilinear sampling (pixel centres at i + 0.5, as in
// COLMAP, so a point projected with the camera model samples directly).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace asbuilt::reconstruction {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // row-major, 3 bytes a pixel
  const uint8_t* At(int x, int y) const { return pixels.data() + 3 * (static_cast<size_t>(y) * width + x); }
};

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<float> values;  // row-major, [0, 1]

  float At(int x, int y) const { return values[static_cast<size_t>(y) * width + x]; }
  // Bilinear at image point (u, v) (pixel centres at +0.5); false outside
  // the centres' hull.
  bool Sample(double u, double v, float& out) const {
    const double x = u - 0.5, y = v - 0.5;
    if (!(x >= 0.0 && y >= 0.0 && x <= width - 1.0 && y <= height - 1.0)) return false;
    const int x0 = std::min(static_cast<int>(x), width - 2 < 0 ? 0 : width - 2);
    const int y0 = std::min(static_cast<int>(y), height - 2 < 0 ? 0 : height - 2);
    const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    const float* row0 = values.data() + static_cast<size_t>(y0) * width + x0;
    const float* row1 = row0 + (height > 1 ? width : 0);
    const int dx = width > 1 ? 1 : 0;
    const float top = row0[0] + fx * (row0[dx] - row0[0]);
    const float bottom = row1[0] + fx * (row1[dx] - row1[0]);
    out = top + fy * (bottom - top);
    return true;
  }
};

// Luma (Rec. 601) in [0, 1].
inline GrayImage ToGray(const RgbImage& rgb) {
  GrayImage g;
  g.width = rgb.width;
  g.height = rgb.height;
  g.values.resize(static_cast<size_t>(rgb.width) * rgb.height);
  for (size_t i = 0; i < g.values.size(); ++i) {
    const uint8_t* p = rgb.pixels.data() + 3 * i;
    g.values[i] = (0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2]) / 255.0f;
  }
  return g;
}

}  // namespace asbuilt::reconstruction
