#include "core/synth/mep_layout.h"

#include <algorithm>

namespace asbuilt::synth {

namespace {
using Eigen::Vector3d;
constexpr double kRod = 0.012;     // M12 threaded rod, as a square section
constexpr double kStrut = 0.041;   // 41 mm strut channel, as a square section
constexpr double kStrutOverhang = 0.06;
}  // namespace

bim::DesignPort MakePort(const Vector3d& at, const Vector3d& outward) {
  bim::DesignPort p;
  p.position = at;
  p.direction = outward;
  return p;
}

void TranslateComponent(bim::DesignComponent& c, const Vector3d& by) {
  c.start += by;
  c.end += by;
  for (auto& p : c.ports) p.position += by;
}

Eigen::AlignedBox3d BoxOf(const bim::StructuralElement& e) {
  Eigen::AlignedBox3d box;
  for (int k = 0; k < 8; ++k) {
    const Vector3d sign((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
    box.extend(Vector3d(e.centre + e.axes * sign.cwiseProduct(e.half_extents)));
  }
  return box;
}

bim::StructuralElement AxisBox(bim::StructureKind kind, const Vector3d& lo, const Vector3d& hi) {
  bim::StructuralElement e;
  e.kind = kind;
  e.centre = 0.5 * (lo + hi);
  e.half_extents = 0.5 * (hi - lo);
  return e;
}

double CeilingAt(const MepLayout& layout, double x, double y) {
  double ceiling = layout.storey_height;
  for (const auto& e : layout.design.structure) {
    if (e.kind != bim::StructureKind::kBeam) continue;
    const Eigen::AlignedBox3d b = BoxOf(e);
    if (x >= b.min().x() && x <= b.max().x() && y >= b.min().y() && y <= b.max().y()) {
      ceiling = std::min(ceiling, b.min().z());
    }
  }
  return ceiling;
}

std::vector<bim::StructuralElement> HangerBoxes(const MepLayout& layout, const bim::DesignComponent& segment,
                                                double along) {
  const Vector3d d = (segment.end - segment.start).normalized();
  const Vector3d at = segment.start + along * d;
  const Vector3d across = Vector3d::UnitZ().cross(d).normalized();
  std::vector<bim::StructuralElement> boxes;
  const auto rod = [&](const Vector3d& foot) {
    const double top = CeilingAt(layout, foot.x(), foot.y());
    if (top - foot.z() < 0.02) return;
    const Vector3d half(0.5 * kRod, 0.5 * kRod, 0.0);
    boxes.push_back(AxisBox(bim::StructureKind::kOther, Vector3d(foot - half), Vector3d(foot.x() + half.x(),
                                                                                          foot.y() + half.y(), top)));
  };
  if (segment.section.shape == bim::SectionShape::kRound) {
    rod(at + segment.section.radius * Vector3d::UnitZ());
    return boxes;
  }
  // Trapeze: a strut under the duct, a rod at each end of it.
  const double reach = 0.5 * segment.section.width + kStrutOverhang;
  const double bottom = at.z() - 0.5 * segment.section.height;
  const Vector3d a = at - reach * across, b = at + reach * across;
  Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const Vector3d half_strut = 0.5 * kStrut * d.cwiseAbs();
  lo = lo - half_strut;
  hi = hi + half_strut;
  lo.z() = bottom - kStrut;
  hi.z() = bottom;
  boxes.push_back(AxisBox(bim::StructureKind::kOther, lo, hi));
  for (const Vector3d& end : {a, b}) rod(Vector3d(end.x(), end.y(), bottom));
  return boxes;
}

}  // namespace asbuilt::synth
