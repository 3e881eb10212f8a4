#include "core/bim_update/deviation_plan.h"

#include <cairo.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>

#include "core/bim_update/bim_update_report.h"

namespace asbuilt::bim {
namespace {

struct Rgb {
  double r, g, b;
};

// Green -> yellow -> orange -> red over [tolerance, max].
Rgb DeviationColour(double deviation, const DeviationPlanOptions& o) {
  if (deviation <= o.tolerance) return {0.10, 0.65, 0.25};
  const double f = std::clamp((deviation - o.tolerance) / (o.max_deviation - o.tolerance), 0.0, 1.0);
  if (f < 0.5) return {0.95, 0.85 - 0.3 * f, 0.1};
  return {0.95, 0.70 - 1.2 * (f - 0.5), 0.1};
}

class Plan {
 public:
  Plan(const BimUpdateResult& r, const DeviationPlanOptions& o) : r_(r), o_(o) {}

  Result<std::string> Draw() {
    if (!Bounds()) return Error{ErrorCode::kInvalidData, "deviation plan: the design has nothing to draw"};
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, o_.width_px, o_.height_px), cairo_surface_destroy);
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), cairo_destroy);
    cr_ = cr.get();
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    DrawStructure();
    DrawComponents();
    DrawLegend();
    cairo_surface_flush(surface.get());
    std::string png;
    const cairo_status_t status = cairo_surface_write_to_png_stream(
        surface.get(),
        [](void* closure, const unsigned char* data, unsigned int length) {
          static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
          return CAIRO_STATUS_SUCCESS;
        },
        &png);
    if (status != CAIRO_STATUS_SUCCESS)
      return Error{ErrorCode::kInternal, std::string("deviation plan: ") + cairo_status_to_string(status)};
    return png;
  }

 private:
  bool Bounds() {
    Eigen::AlignedBox2d box;
    for (const StructuralElement& s : r_.design.structure)
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner =
            s.centre + s.axes * Eigen::Vector3d((i & 1 ? 1 : -1) * s.half_extents.x(),
                                                (i & 2 ? 1 : -1) * s.half_extents.y(),
                                                (i & 4 ? 1 : -1) * s.half_extents.z());
        box.extend(corner.head<2>());
      }
    for (const ComponentVerdict& v : r_.verdicts) {
      box.extend(v.update.start.head<2>());
      box.extend(v.update.end.head<2>());
    }
    for (const DesignComponent& d : r_.design.components) {
      box.extend(d.start.head<2>());
      box.extend(d.end.head<2>());
    }
    if (box.isEmpty()) return false;
    // Coordinates relative to the box's corner keep a georeferenced plan in
    // the precision of the drawing's doubles.
    origin_ = box.min();
    const Eigen::Vector2d size = (box.max() - box.min()).cwiseMax(1.0);
    const double draw_w = o_.width_px - 2.0 * kMargin - kLegendWidth, draw_h = o_.height_px - 2.0 * kMargin;
    scale_ = std::min(draw_w / size.x(), draw_h / size.y());
    offset_ = Eigen::Vector2d(kMargin + 0.5 * (draw_w - scale_ * size.x()), kMargin + 0.5 * (draw_h - scale_ * size.y()));
    height_ = size.y();
    return true;
  }

  Eigen::Vector2d Px(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d q = p.head<2>() - origin_;
    return {offset_.x() + scale_ * q.x(), offset_.y() + scale_ * (height_ - q.y())};
  }

  void Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width) {
    const Eigen::Vector2d pa = Px(a), pb = Px(b);
    cairo_set_line_width(cr_, width);
    cairo_move_to(cr_, pa.x(), pa.y());
    cairo_line_to(cr_, pb.x(), pb.y());
    cairo_stroke(cr_);
  }

  void Dot(const Eigen::Vector3d& a, double radius) {
    const Eigen::Vector2d p = Px(a);
    cairo_arc(cr_, p.x(), p.y(), radius, 0, 2 * std::numbers::pi);
    cairo_fill(cr_);
  }

  void DrawStructure() {
    cairo_set_source_rgb(cr_, 0.78, 0.78, 0.78);
    for (const StructuralElement& s : r_.design.structure) {
      // The box's footprint: its 4 lowest corners in plan.
      Eigen::Vector3d c[4];
      for (int i = 0; i < 4; ++i)
        c[i] = s.centre + s.axes * Eigen::Vector3d((i == 1 || i == 2 ? 1 : -1) * s.half_extents.x(),
                                                   (i >= 2 ? 1 : -1) * s.half_extents.y(), 0.0);
      if (s.kind == StructureKind::kSlab) continue;  // a slab covers the whole plan
      for (int i = 0; i < 4; ++i) Line(c[i], c[(i + 1) % 4], 1.0);
    }
  }

  double WidthPx(const DesignSection& s) const {
    const double size = s.shape == SectionShape::kRound ? 2.0 * s.radius : std::max(s.width, s.height);
    return std::clamp(size * scale_, 1.5, 14.0);
  }

  void DrawComponents() {
    // Design positions first (thin grey), then the as-built ones over them.
    for (const DesignComponent& d : r_.design.components) {
      cairo_set_source_rgb(cr_, 0.55, 0.55, 0.6);
      if (d.start == d.end) Dot(d.start, 2.0); else Line(d.start, d.end, 1.0);
    }
    for (const ComponentVerdict& v : r_.verdicts) {
      const ComponentUpdate& u = v.update;
      const double w = WidthPx(u.section);
      if (u.status == UpdateStatus::kMissing) {
        const double dash[] = {6.0, 4.0};
        cairo_set_dash(cr_, dash, 2, 0);
        cairo_set_source_rgb(cr_, 0.35, 0.35, 0.35);
        if (u.start == u.end) Dot(u.start, 0.6 * w + 2); else Line(u.start, u.end, w);
        cairo_set_dash(cr_, nullptr, 0, 0);
        continue;
      }
      const Rgb c = u.status == UpdateStatus::kExtra ? Rgb{0.85, 0.1, 0.75} : DeviationColour(u.deviation, o_);
      cairo_set_source_rgb(cr_, c.r, c.g, c.b);
      if (u.start == u.end) Dot(u.start, 0.6 * w + 2); else Line(u.start, u.end, w);
    }
  }

  void Text(double x, double y, const std::string& s, double size = 14) {
    cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
    cairo_move_to(cr_, x, y);
    cairo_show_text(cr_, s.c_str());
  }

  void Swatch(double x, double y, Rgb c) {
    cairo_set_source_rgb(cr_, c.r, c.g, c.b);
    cairo_rectangle(cr_, x, y - 11, 26, 12);
    cairo_fill(cr_);
  }

  static std::string Mm(double m) { return std::to_string(static_cast<int>(std::lround(m * 1000.0))) + " mm"; }

  void DrawLegend() {
    const double x = o_.width_px - kLegendWidth + 10;
    double y = kMargin + 10;
    Text(x, y, "Deviation (plan view)", 18);
    y += 34;
    const struct {
      double d;
      const char* label;
    } steps[] = {{0.0, "within "}, {o_.tolerance + 0.25 * (o_.max_deviation - o_.tolerance), ""},
                 {o_.tolerance + 0.6 * (o_.max_deviation - o_.tolerance), ""}, {o_.max_deviation, "over "}};
    for (const auto& s : steps) {
      Swatch(x, y, DeviationColour(s.d, o_));
      std::string label = s.label;
      label += Mm(s.d == 0.0 ? o_.tolerance : s.d);
      Text(x + 36, y, label);
      y += 24;
    }
    Swatch(x, y, {0.85, 0.1, 0.75});
    Text(x + 36, y, "extra (not in design)");
    y += 24;
    Swatch(x, y, {0.35, 0.35, 0.35});
    Text(x + 36, y, "missing (dashed)");
    y += 24;
    Swatch(x, y, {0.55, 0.55, 0.6});
    Text(x + 36, y, "design position");
    y += 40;
    const VerdictSummary& s = r_.summary;
    const std::pair<const char*, int> counts[] = {
        {"confirmed ", s.confirmed}, {"corrected ", s.corrected}, {"missing ", s.missing}, {"extra ", s.extra}};
    for (const auto& [name, n] : counts) {
      std::string line = name;
      line += std::to_string(n);
      Text(x, y, line);
      y += 22;
    }
    std::string line = "mean deviation ";
    line += Mm(s.mean_deviation);
    Text(x, y, line);
    y += 40;
    // Scale bar: a round length near 150 px.
    const double target_m = 150.0 / scale_;
    const double p10 = std::pow(10.0, std::floor(std::log10(target_m)));
    const double bar_m = target_m >= 5 * p10 ? 5 * p10 : (target_m >= 2 * p10 ? 2 * p10 : p10);
    cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr_, 3);
    cairo_move_to(cr_, x, y);
    cairo_line_to(cr_, x + bar_m * scale_, y);
    cairo_stroke(cr_);
    std::string bar = bar_m >= 1 ? std::to_string(static_cast<int>(bar_m)) + " m" : Mm(bar_m);
    Text(x, y + 20, bar);
  }

  static constexpr double kMargin = 30.0;
  static constexpr double kLegendWidth = 260.0;
  const BimUpdateResult& r_;
  const DeviationPlanOptions& o_;
  cairo_t* cr_ = nullptr;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero(), offset_ = Eigen::Vector2d::Zero();
  double scale_ = 1.0, height_ = 1.0;
};

}  // namespace

Result<std::string> DrawDeviationPlan(const BimUpdateResult& result, const DeviationPlanOptions& options) {
  if (options.width_px < 200 || options.width_px > 20000 || options.height_px < 200 || options.height_px > 20000)
    return Error{ErrorCode::kInvalidArgument, "deviation plan size must be 200..20000 px"};
  if (!(options.tolerance > 0 && options.max_deviation > options.tolerance))
    return Error{ErrorCode::kInvalidArgument, "deviation plan needs 0 < tolerance < max_deviation"};
  return Plan(result, options).Draw();
}

}  // namespace asbuilt::bim
