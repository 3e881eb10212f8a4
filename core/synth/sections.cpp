#include "core/synth/sections.h"

namespace asbuilt::synth {

Ring2d ISection(double depth, double flange_width, double web_thickness, double flange_thickness) {
  const double h = depth / 2, b = flange_width / 2, w = web_thickness / 2, f = flange_thickness;
  return {{-b, -h}, {b, -h},     {b, -h + f},  {w, -h + f},  {w, h - f},   {b, h - f},
          {b, h},   {-b, h},     {-b, h - f},  {-w, h - f},  {-w, -h + f}, {-b, -h + f}};
}

Ring2d RectangleSection(double width, double height) {
  const double w = width / 2;
  return {{-w, 0.0}, {w, 0.0}, {w, height}, {-w, height}};
}

Ring2d TrapezoidSection(double bottom_width, double top_width, double height) {
  const double b = bottom_width / 2, t = top_width / 2;
  return {{-b, 0.0}, {b, 0.0}, {t, height}, {-t, height}};
}

Ring2d InvertedTeeSection(double base_width, double ledge_height, double stem_width, double height) {
  const double b = base_width / 2, s = stem_width / 2;
  return {{-b, 0.0}, {b, 0.0}, {b, ledge_height}, {s, ledge_height},
          {s, height}, {-s, height}, {-s, ledge_height}, {-b, ledge_height}};
}

Ring2d HammerheadSection(double top_length, double bottom_length, double height, double end_height,
                         double seat_width, double seat_depth) {
  const double t = top_length / 2, b = bottom_length / 2;
  const double seat_floor = height - seat_depth;
  // The soffit slopes from (b, 0) up to (t, height - end_height).
  return {{-b, 0.0},
          {b, 0.0},
          {t, height - end_height},
          {t, seat_floor},
          {t - seat_width, seat_floor},
          {t - seat_width, height},
          {-(t - seat_width), height},
          {-(t - seat_width), seat_floor},
          {-t, seat_floor},
          {-t, height - end_height}};
}

}  // namespace asbuilt::synth
