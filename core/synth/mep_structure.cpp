#include "core/synth/mep_structure.h"

#include <algorithm>
#include <cmath>

namespace asbuilt::synth {

namespace {

using Eigen::AlignedBox3d;
using Eigen::Vector3d;
using bim::StructureKind;

constexpr double kWallThickness = 0.25;
constexpr double kSlabThickness = 0.3;
constexpr double kBeamWidth = 0.3;
constexpr double kCoreWall = 0.2;

// Grid lines from `first` with irregular spacing, at least `margin` from both ends.
std::vector<double> GridLines(Rng& rng, double extent, double first_lo, double first_hi, double step_lo,
                              double step_hi, double margin) {
  std::vector<double> lines;
  for (double at = rng.Uniform(first_lo, first_hi); at < extent - margin; at += rng.Uniform(step_lo, step_hi)) {
    lines.push_back(at);
  }
  if (lines.empty()) lines.push_back(extent * rng.Uniform(0.4, 0.6));
  return lines;
}

class StructureBuilder {
 public:
  StructureBuilder(MepLayout& layout, Rng& rng) : l_(layout), rng_(rng) {}

  void Build() {
    Slabs();
    Walls();
    xs_ = GridLines(rng_, l_.width, 2.5, 4.5, 5.5, 8.5, 2.0);
    ys_ = GridLines(rng_, l_.depth, 2.5, 4.0, 4.5, 7.5, 2.0);
    Columns();
    Beams();
    if (!Core()) PartitionWall();
    Clutter();
  }

 private:
  void Add(StructureKind kind, const Vector3d& lo, const Vector3d& hi, bool obstacle) {
    l_.design.structure.push_back(AxisBox(kind, lo, hi));
    if (obstacle) l_.obstacles.push_back(AlignedBox3d(lo, hi));
  }

  void Slabs() {
    const double w = l_.width, d = l_.depth, h = l_.storey_height, t = kWallThickness;
    Add(StructureKind::kSlab, Vector3d(-t, -t, -kSlabThickness), Vector3d(w + t, d + t, 0.0), false);
    Add(StructureKind::kSlab, Vector3d(-t, -t, h), Vector3d(w + t, d + t, h + kSlabThickness), false);
  }

  void Walls() {
    const double w = l_.width, d = l_.depth, h = l_.storey_height, t = kWallThickness;
    Add(StructureKind::kWall, Vector3d(-t, -t, 0), Vector3d(w + t, 0, h), true);
    Add(StructureKind::kWall, Vector3d(-t, d, 0), Vector3d(w + t, d + t, h), true);
    Add(StructureKind::kWall, Vector3d(-t, 0, 0), Vector3d(0, d, h), true);
    Add(StructureKind::kWall, Vector3d(w, 0, 0), Vector3d(w + t, d, h), true);
  }

  void Columns() {
    column_ = rng_.Uniform(0.35, 0.5);
    const double c = 0.5 * column_;
    const double bottom_of_beams = l_.storey_height - l_.beam_depth;
    for (double x : xs_) {
      for (double y : ys_) {
        Add(StructureKind::kColumn, Vector3d(x - c, y - c, 0), Vector3d(x + c, y + c, bottom_of_beams), true);
      }
    }
  }

  void Beams() {
    const double h = l_.storey_height, b = 0.5 * kBeamWidth, z0 = h - l_.beam_depth;
    for (double x : xs_) Add(StructureKind::kBeam, Vector3d(x - b, 0, z0), Vector3d(x + b, l_.depth, h), true);
    for (double y : ys_) Add(StructureKind::kBeam, Vector3d(0, y - b, z0), Vector3d(l_.width, y + b, h), true);
  }

  bool ClearOfColumns(const AlignedBox3d& footprint, double clearance) const {
    for (double x : xs_) {
      for (double y : ys_) {
        const double c = 0.5 * column_ + clearance;
        const AlignedBox3d col(Vector3d(x - c, y - c, -1), Vector3d(x + c, y + c, 100));
        if (col.intersects(footprint)) return false;
      }
    }
    return true;
  }

  // A lift/stair core: four walls round a rectangle, off centre.
  bool Core() {
    const double cw = std::min(3.2, 0.22 * l_.width), cd = std::min(2.6, 0.22 * l_.depth);
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double x0 = rng_.Uniform(1.0, l_.width - 1.0 - cw), y0 = rng_.Uniform(1.0, l_.depth - 1.0 - cd);
      // Off centre: the core's centre keeps away from the floor's centre lines.
      if (std::abs(x0 + 0.5 * cw - 0.5 * l_.width) < 0.15 * l_.width) continue;
      if (std::abs(y0 + 0.5 * cd - 0.5 * l_.depth) < 0.1 * l_.depth) continue;
      const AlignedBox3d footprint(Vector3d(x0, y0, 0), Vector3d(x0 + cw, y0 + cd, l_.storey_height));
      if (!ClearOfColumns(footprint, 0.8)) continue;
      const double h = l_.storey_height, t = kCoreWall;
      Add(StructureKind::kWall, Vector3d(x0, y0, 0), Vector3d(x0 + cw, y0 + t, h), true);
      Add(StructureKind::kWall, Vector3d(x0, y0 + cd - t, 0), Vector3d(x0 + cw, y0 + cd, h), true);
      Add(StructureKind::kWall, Vector3d(x0, y0 + t, 0), Vector3d(x0 + t, y0 + cd - t, h), true);
      Add(StructureKind::kWall, Vector3d(x0 + cw - t, y0 + t, 0), Vector3d(x0 + cw, y0 + cd - t, h), true);
      return true;
    }
    return false;
  }

  void PartitionWall() {
    const double x = l_.width * rng_.Uniform(0.25, 0.4), length = l_.depth * rng_.Uniform(0.25, 0.35);
    Add(StructureKind::kWall, Vector3d(x, 0, 0), Vector3d(x + 0.15, length, l_.storey_height), true);
  }

  // Cabinets and crates on the floor: occlusion, and "other" points.
  void Clutter() {
    const int count = 3 + static_cast<int>(rng_.UniformInt(3));
    for (int k = 0, attempt = 0; k < count && attempt < 100; ++attempt) {
      const bool cabinet = k % 2 == 0;
      const Vector3d size = cabinet ? Vector3d(0.6, 0.45, 1.8) : Vector3d(1.2, 0.8, rng_.Uniform(0.3, 0.9));
      const Vector3d lo(rng_.Uniform(0.3, l_.width - 0.3 - size.x()), rng_.Uniform(0.3, l_.depth - 0.3 - size.y()), 0);
      const AlignedBox3d box(lo, lo + size);
      const bool free = std::none_of(l_.obstacles.begin(), l_.obstacles.end(), [&](const AlignedBox3d& o) {
        return o.intersects(AlignedBox3d(box.min() - Vector3d(0.3, 0.3, 0), box.max() + Vector3d(0.3, 0.3, 0)));
      });
      if (!free) continue;
      l_.clutter.push_back(AxisBox(StructureKind::kOther, box.min(), box.max()));
      ++k;
    }
  }

  MepLayout& l_;
  Rng& rng_;
  std::vector<double> xs_, ys_;
  double column_ = 0.4;
};

}  // namespace

void AddMepStructure(MepLayout& layout, Rng& rng) { StructureBuilder(layout, rng).Build(); }

}  // namespace asbuilt::synth
