#include "core/measurement/dimension_drawing.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

namespace asbuilt {

namespace {

constexpr double kWidth = 1587.0, kHeight = 1123.0;  // A3 landscape at 96 dpi
constexpr double kMargin = 40.0;
constexpr double kTitleHeight = 150.0;

// The component's frame: along its longest horizontal edge, across, up.
struct Axes {
  Eigen::Vector3d along, across, up;
};

Axes ComponentAxes(const MeasurementTree& tree, const Eigen::Vector3d& up_hint) {
  Axes a;
  a.up = up_hint.normalized();
  double best = -1.0;
  a.along = a.up.unitOrthogonal();
  for (const auto& e : tree.edges()) {
    Eigen::Vector3d v = e.end - e.start;
    v -= v.dot(a.up) * a.up;
    if (v.norm() > best) {
      best = v.norm();
      a.along = v.normalized();
    }
  }
  a.across = a.up.cross(a.along).normalized();
  return a;
}

struct View {
  const char* name;
  Eigen::Vector3d u, v;  // page right, page up
  double x0 = 0, y0 = 0, w = 0, h = 0;  // box on the page
  double umin = 0, vmin = 0, scale = 1;
  Eigen::Vector2d Page(const Eigen::Vector3d& p) const {
    return {x0 + (u.dot(p) - umin) * scale, y0 + h - (v.dot(p) - vmin) * scale};
  }
};

void Extent(const MeasurementTree& tree, const Eigen::Vector3d& d, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const auto& e : tree.edges()) {
    for (const auto& p : {e.start, e.end}) {
      lo = std::min(lo, d.dot(p));
      hi = std::max(hi, d.dot(p));
    }
  }
}

// Plan and elevation share the along axis; the end view sits right of the
// elevation. One scale for all three, as on a drawing.
std::array<View, 3> LayoutViews(const MeasurementTree& tree, const Axes& a) {
  std::array<View, 3> views = {View{"PLAN", a.along, a.across}, View{"ELEVATION", a.along, a.up},
                               View{"END VIEW", a.across, a.up}};
  double lo[3], hi[3];
  const Eigen::Vector3d dirs[3] = {a.along, a.across, a.up};
  for (int i = 0; i < 3; ++i) Extent(tree, dirs[i], lo[i], hi[i]);
  const double L = std::max(hi[0] - lo[0], 1e-3), W = std::max(hi[1] - lo[1], 1e-3), H = std::max(hi[2] - lo[2], 1e-3);
  const double gap = 90.0;
  // Room for the 30 pt indent and the labels right of the end view.
  const double avail_w = kWidth - 2 * kMargin - gap - 90.0, avail_h = kHeight - 2 * kMargin - kTitleHeight - 2 * gap;
  const double scale = std::min(avail_w / (L + W), avail_h / (W + H));
  const double left = kMargin + 30.0, top = kMargin + 40.0;
  views[0].x0 = left, views[0].y0 = top, views[0].w = L * scale, views[0].h = W * scale;
  views[1].x0 = left, views[1].y0 = top + W * scale + gap, views[1].w = L * scale, views[1].h = H * scale;
  views[2].x0 = left + L * scale + gap, views[2].y0 = views[1].y0, views[2].w = W * scale, views[2].h = H * scale;
  for (int i = 0; i < 3; ++i) {
    views[i].scale = scale;
    const int ui = i == 2 ? 1 : 0, vi = i == 0 ? 1 : 2;
    views[i].umin = lo[ui];
    views[i].vmin = lo[vi];
  }
  return views;
}

// The view in which an edge appears longest (the one its direction lies in).
int BestView(const std::array<View, 3>& views, const EdgeNode& e) {
  int best = 0;
  double longest = -1.0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = e.end - e.start;
    const double shown = std::hypot(views[i].u.dot(d), views[i].v.dot(d));
    if (shown > longest + 1e-9) {
      longest = shown;
      best = i;
    }
  }
  return best;
}

void DrawText(cairo_t* cr, double x, double y, const std::string& text, double size, bool centred = false) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_move_to(cr, centred ? x - ext.width / 2 - ext.x_bearing : x, y);
  cairo_show_text(cr, text.c_str());
}

std::string Millimetres(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", metres * 1000.0);
  return buf;
}

// Edges that coincide in a view (the two top edges of a stem in the
// elevation) would print their labels on top of each other: an equal label
// close to one already placed is left out, a different one moves down.
bool PlaceLabel(std::vector<std::pair<Eigen::Vector2d, std::string>>& placed, Eigen::Vector2d& at,
                const std::string& text) {
  for (const auto& [p, t] : placed) {
    if ((p - at).norm() > 14.0) continue;
    if (t == text) return false;
    at.y() += 15.0;
  }
  placed.emplace_back(at, text);
  return true;
}

void DrawEdges(cairo_t* cr, const MeasurementTree& tree, const std::vector<Dimension>& dims,
               const std::array<View, 3>& views) {
  std::vector<std::pair<Eigen::Vector2d, std::string>> placed;
  for (size_t k = 0; k < tree.edges().size(); ++k) {
    const EdgeNode& e = tree.edges()[k];
    const LineNode* line = tree.FindLine(e.line);
    const bool reentrant = line && line->reentrant;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d a = views[i].Page(e.start), b = views[i].Page(e.end);
      cairo_set_source_rgb(cr, reentrant ? 0.8 : 0.05, reentrant ? 0.2 : 0.2, reentrant ? 0.1 : 0.6);
      const double dash[] = {8.0, 5.0};
      cairo_set_dash(cr, dash, e.open() ? 2 : 0, 0);
      cairo_set_line_width(cr, 1.6);
      cairo_move_to(cr, a.x(), a.y());
      cairo_line_to(cr, b.x(), b.y());
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0);
    const int best = BestView(views, e);
    Eigen::Vector2d mid = views[best].Page(0.5 * (e.start + e.end));
    double length = e.length();
    for (const auto& d : dims) {
      if (d.edge == k) length = d.value;
    }
    const std::string label = (e.open() ? ">=" : "") + Millimetres(length);
    if (!PlaceLabel(placed, mid, label)) continue;
    cairo_set_source_rgb(cr, 0.75, 0.0, 0.0);
    DrawText(cr, mid.x() + 4, mid.y() - 4, label, 13.0);
  }
}

void DrawCorners(cairo_t* cr, const MeasurementTree& tree, const std::array<View, 3>& views) {
  cairo_set_source_rgb(cr, 0.0, 0.45, 0.0);
  for (const auto& c : tree.corners()) {
    for (const auto& v : views) {
      const Eigen::Vector2d p = v.Page(c.position);
      cairo_arc(cr, p.x(), p.y(), 2.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
}

void DrawTitleBlock(cairo_t* cr, const MeasurementTree& tree, const DrawingInfo& info, double scale) {
  const double y = kHeight - kMargin - kTitleHeight;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, kMargin, y, kWidth - 2 * kMargin, kTitleHeight);
  cairo_stroke(cr);
  size_t open = 0;
  for (const auto& e : tree.edges()) open += e.open();
  char counts[200];
  std::snprintf(counts, sizeof counts,
                "%zu planes, %zu lines, %zu corners, %zu edges (%zu open, dashed); lengths in mm; scale 1:%.0f",
                tree.planes().size(), tree.lines().size(), tree.corners().size(), tree.edges().size(), open,
                1000.0 / (scale / (96.0 / 25.4)));
  DrawText(cr, kMargin + 12, y + 28, info.title, 20.0);
  DrawText(cr, kMargin + 12, y + 52, counts, 14.0);
  double line = y + 74;
  for (const auto& note : info.notes) {
    if (line > kHeight - kMargin - 8) break;
    DrawText(cr, kMargin + 12, line, note, 13.0);
    line += 18;
  }
}

void Draw(cairo_t* cr, const MeasurementTree& tree, const std::vector<Dimension>& dims, const DrawingInfo& info) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const Axes axes = ComponentAxes(tree, info.up);
  const auto views = LayoutViews(tree, axes);
  for (const auto& v : views) {
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    DrawText(cr, v.x0, v.y0 - 16, v.name, 15.0);
  }
  DrawEdges(cr, tree, dims, views);
  DrawCorners(cr, tree, views);
  DrawTitleBlock(cr, tree, info, views[0].scale);
}

Status CheckSurface(cairo_surface_t* surface, const std::string& path) {
  const cairo_status_t status = cairo_surface_status(surface);
  if (status == CAIRO_STATUS_SUCCESS) return Status::Ok();
  return MakeError(ErrorCode::kIoError, path + ": " + cairo_status_to_string(status));
}

}  // namespace

Status WriteDimensionDrawing(const MeasurementTree& tree, const std::vector<Dimension>& dimensions,
                             const DrawingInfo& info, const std::string& svg_path, const std::string& png_path) {
  if (tree.edges().empty()) return MakeError(ErrorCode::kDegenerate, "dimension drawing: the tree has no edges");
  cairo_surface_t* svg = cairo_svg_surface_create(svg_path.c_str(), kWidth, kHeight);
  if (Status s = CheckSurface(svg, svg_path); !s.ok()) {
    cairo_surface_destroy(svg);
    return s;
  }
  cairo_t* cr = cairo_create(svg);
  Draw(cr, tree, dimensions, info);
  cairo_destroy(cr);
  cairo_surface_finish(svg);
  Status svg_status = CheckSurface(svg, svg_path);
  cairo_surface_destroy(svg);
  if (!svg_status.ok()) return svg_status;

  cairo_surface_t* png = cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(kWidth), static_cast<int>(kHeight));
  cr = cairo_create(png);
  Draw(cr, tree, dimensions, info);
  cairo_destroy(cr);
  const cairo_status_t written = cairo_surface_write_to_png(png, png_path.c_str());
  cairo_surface_destroy(png);
  if (written != CAIRO_STATUS_SUCCESS) {
    return MakeError(ErrorCode::kIoError, png_path + ": " + cairo_status_to_string(written));
  }
  return Status::Ok();
}

}  // namespace asbuilt
