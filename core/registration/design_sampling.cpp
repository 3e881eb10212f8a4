#include "core/registration/design_sampling.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace asbuilt::registration {

namespace {

// An oriented box in the local frame.
struct LocalBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_half = Eigen::Vector3d::Zero();  // half size of its axis-aligned bounds
};

LocalBox MakeLocalBox(const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes, const Eigen::Vector3d& half) {
  LocalBox box{centre, axes, half, Eigen::Vector3d::Zero()};
  box.aabb_half = axes.cwiseAbs() * half;
  return box;
}

bool InsideGrown(const LocalBox& box, const Eigen::Vector3d& p, double margin) {
  const Eigen::Vector3d q = box.axes.transpose() * (p - box.centre);
  return (q.cwiseAbs().array() < (box.half.array() + margin)).all();
}

bool AabbOverlap(const LocalBox& a, const LocalBox& b, double margin) {
  return ((a.centre - b.centre).cwiseAbs().array() <= (a.aabb_half + b.aabb_half).array() + margin).all();
}

// Collects samples (double, local frame) into a cloud of float offsets from
// the double origin, keeping a running count against the cap.
class SampleSink {
 public:
  SampleSink(const Eigen::Vector3d& origin, size_t max_points) : cloud_(origin), max_points_(max_points) {}

  // False when `more` further samples would pass the cap.
  bool Admit(double more) {
    planned_ += more;
    return planned_ <= static_cast<double>(max_points_);
  }
  void Add(const Eigen::Vector3d& local, const Eigen::Vector3d& normal, int32_t id, int32_t label) {
    cloud_.positions().push_back(local.cast<float>());
    cloud_.normals().push_back(normal.cast<float>());
    cloud_.object_ids().push_back(id);
    cloud_.labels().push_back(label);
  }
  PointCloud Take() { return std::move(cloud_); }

 private:
  PointCloud cloud_;
  size_t max_points_;
  double planned_ = 0.0;
};

int Divisions(double length, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
}

// Samples per face of `box` for the faces in face_mask (bit 2a: -axis a, 2a+1: +axis a).
double FaceSampleCount(const LocalBox& box, double spacing, int face_mask) {
  double total = 0.0;
  for (int face = 0; face < 6; ++face) {
    if ((face_mask & (1 << face)) == 0) continue;
    const int a = face / 2;
    const int b = (a + 1) % 3;
    const int c = (a + 2) % 3;
    total += static_cast<double>(Divisions(2.0 * box.half[b], spacing)) * Divisions(2.0 * box.half[c], spacing);
  }
  return total;
}

// Cell-centred grid on each chosen face; `hidden` decides which to drop.
template <typename HiddenFn>
void SampleBoxFaces(const LocalBox& box, double spacing, int face_mask, int32_t id, int32_t label,
                    const HiddenFn& hidden, SampleSink& sink) {
  for (int face = 0; face < 6; ++face) {
    if ((face_mask & (1 << face)) == 0) continue;
    const int a = face / 2;
    const double sign = (face % 2 == 0) ? -1.0 : 1.0;
    const int b = (a + 1) % 3;
    const int c = (a + 2) % 3;
    const int nb = Divisions(2.0 * box.half[b], spacing);
    const int nc = Divisions(2.0 * box.half[c], spacing);
    const Eigen::Vector3d normal = sign * box.axes.col(a);
    const Eigen::Vector3d face_centre = box.centre + box.half[a] * normal;
    for (int i = 0; i < nb; ++i) {
      const double u = -box.half[b] + (i + 0.5) * 2.0 * box.half[b] / nb;
      for (int j = 0; j < nc; ++j) {
        const double v = -box.half[c] + (j + 0.5) * 2.0 * box.half[c] / nc;
        const Eigen::Vector3d p = face_centre + u * box.axes.col(b) + v * box.axes.col(c);
        if (!hidden(p)) sink.Add(p, normal, id, label);
      }
    }
  }
}

std::string ElementName(const bim::StructuralElement& e) {
  return fmt::format("structural element #{} ({})", e.step_id, e.guid.empty() ? "no GUID" : e.guid);
}

std::string ComponentName(const bim::DesignComponent& c) {
  return fmt::format("component #{} ({})", c.step_id, c.guid.empty() ? "no GUID" : c.guid);
}

Status CheckElement(const bim::StructuralElement& e) {
  if (!e.centre.allFinite() || !e.axes.allFinite() || !e.half_extents.allFinite()) {
    return MakeError(ErrorCode::kInvalidData, ElementName(e) + ": non-finite centre, axes or size");
  }
  if ((e.half_extents.array() < 0.0).any()) {
    return MakeError(ErrorCode::kInvalidData, ElementName(e) + ": negative half extent");
  }
  if (!(e.axes.transpose() * e.axes).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
    return MakeError(ErrorCode::kInvalidData, ElementName(e) + ": box axes are not orthonormal");
  }
  return Status::Ok();
}

Status CheckOptions(const DesignSamplingOptions& options) {
  if (!(options.spacing >= 0.001 && options.spacing <= 10.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("sampling spacing must be in [0.001, 10] m, got {}", options.spacing));
  }
  if (!std::isfinite(options.contact_margin) || options.contact_margin > 10.0 * options.spacing) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("contact_margin must be finite and at most 10 x spacing, got {}",
                                 options.contact_margin));
  }
  if (options.origin && !options.origin->allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "sampling origin must be finite");
  }
  return Status::Ok();
}

Error TooMany(const DesignSamplingOptions& options) {
  return MakeError(ErrorCode::kResourceExhausted,
                   fmt::format("design sampling at spacing {} m would exceed {} points", options.spacing,
                               options.max_points));
}

// Unit vectors (w, h) across a segment along unit d: w horizontal, h the
// section's vertical axis (w, h, d right-handed); a vertical d takes w = x.
void SectionAxes(const Eigen::Vector3d& d, Eigen::Vector3d& w, Eigen::Vector3d& h) {
  w = d.cross(Eigen::Vector3d::UnitZ());
  if (w.norm() < 1e-6) w = Eigen::Vector3d::UnitX();
  w.normalize();
  h = d.cross(w).normalized();
}

bool UsableSection(const bim::DesignSection& s) {
  if (s.shape == bim::SectionShape::kRound) return std::isfinite(s.radius) && s.radius > 0.0;
  if (s.shape == bim::SectionShape::kRectangular) {
    return std::isfinite(s.width) && std::isfinite(s.height) && s.width > 0.0 && s.height > 0.0;
  }
  return false;
}

// The mantle of a straight run from a to b (local frame) with the section.
double RunSampleCount(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const bim::DesignSection& s,
                      double spacing) {
  const double length = (b - a).norm();
  if (s.shape == bim::SectionShape::kRound) {
    return static_cast<double>(Divisions(length, spacing)) *
           std::max(8, Divisions(2.0 * std::numbers::pi * s.radius, spacing));
  }
  return 2.0 * Divisions(length, spacing) * (Divisions(s.width, spacing) + Divisions(s.height, spacing));
}

void SampleRun(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const bim::DesignSection& s, double spacing,
               int32_t id, int32_t label, SampleSink& sink) {
  const double length = (b - a).norm();
  const Eigen::Vector3d d = (b - a) / length;
  Eigen::Vector3d w, h;
  SectionAxes(d, w, h);
  if (s.shape == bim::SectionShape::kRectangular) {
    Eigen::Matrix3d axes;
    axes << d, w, h;
    const LocalBox box = MakeLocalBox(0.5 * (a + b), axes, Eigen::Vector3d(0.5 * length, 0.5 * s.width, 0.5 * s.height));
    SampleBoxFaces(box, spacing, 0b111100, id, label, [](const Eigen::Vector3d&) { return false; }, sink);
    return;
  }
  const int rings = Divisions(length, spacing);
  const int around = std::max(8, Divisions(2.0 * std::numbers::pi * s.radius, spacing));
  for (int i = 0; i < rings; ++i) {
    const Eigen::Vector3d on_axis = a + ((i + 0.5) * length / rings) * d;
    for (int k = 0; k < around; ++k) {
      const double angle = (k + 0.5 * (i % 2)) * 2.0 * std::numbers::pi / around;
      const Eigen::Vector3d radial = std::cos(angle) * w + std::sin(angle) * h;
      sink.Add(on_axis + s.radius * radial, radial, id, label);
    }
  }
}

// A fitting without ports: a sphere (round) or a closed box (rectangular) at its centre.
double BlobSampleCount(const bim::DesignSection& s, double spacing) {
  if (s.shape == bim::SectionShape::kRound) {
    return std::max(12.0, std::ceil(4.0 * std::numbers::pi * s.radius * s.radius / (spacing * spacing)));
  }
  const LocalBox box = MakeLocalBox(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                    Eigen::Vector3d(0.5 * s.width, 0.5 * s.width, 0.5 * s.height));
  return FaceSampleCount(box, spacing, 0b111111);
}

void SampleBlob(const Eigen::Vector3d& centre, const bim::DesignSection& s, double spacing, int32_t id,
                int32_t label, SampleSink& sink) {
  if (s.shape == bim::SectionShape::kRectangular) {
    const LocalBox box = MakeLocalBox(centre, Eigen::Matrix3d::Identity(),
                                      Eigen::Vector3d(0.5 * s.width, 0.5 * s.width, 0.5 * s.height));
    SampleBoxFaces(box, spacing, 0b111111, id, label, [](const Eigen::Vector3d&) { return false; }, sink);
    return;
  }
  // Fibonacci sphere: near-uniform at any count.
  const int n = static_cast<int>(BlobSampleCount(s, spacing));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) * 2.0 / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d dir(r * std::cos(golden * i), r * std::sin(golden * i), z);
    sink.Add(centre + s.radius * dir, dir, id, label);
  }
}

// The straight runs that stand for a component: a segment's axis, or a
// fitting's stubs from its centre to each port.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> ComponentRuns(const bim::DesignComponent& c,
                                                                       const Eigen::Vector3d& origin) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> runs;
  const Eigen::Vector3d a = c.start - origin;
  if ((c.end - c.start).norm() > 1e-6) {
    runs.emplace_back(a, c.end - origin);
    return runs;
  }
  for (const bim::DesignPort& port : c.ports) {
    if (port.position.allFinite() && (port.position - c.start).norm() > 1e-6) {
      runs.emplace_back(a, port.position - origin);
    }
  }
  return runs;
}

}  // namespace

Eigen::Vector3d DefaultDesignOrigin(const bim::DesignModel& design) {
  Bounds3d bounds;
  for (const bim::StructuralElement& e : design.structure) {
    if (e.centre.allFinite()) bounds.Extend(e.centre);
  }
  if (bounds.empty()) {
    for (const bim::DesignComponent& c : design.components) {
      if (c.start.allFinite()) bounds.Extend(c.start);
    }
  }
  return bounds.empty() ? Eigen::Vector3d::Zero() : bounds.center();
}

Result<PointCloud> SampleStructure(const bim::DesignModel& design, const DesignSamplingOptions& options) {
  if (Status s = CheckOptions(options); !s) return s.error();
  const Eigen::Vector3d origin = options.origin.value_or(DefaultDesignOrigin(design));
  const double margin = options.contact_margin < 0.0 ? 0.5 * options.spacing : options.contact_margin;
  std::vector<LocalBox> boxes;
  boxes.reserve(design.structure.size());
  SampleSink sink(origin, options.max_points);
  for (const bim::StructuralElement& e : design.structure) {
    if (Status s = CheckElement(e); !s) return s.error();
    boxes.push_back(MakeLocalBox(e.centre - origin, e.axes, e.half_extents));
    if (!sink.Admit(FaceSampleCount(boxes.back(), options.spacing, 0b111111))) return TooMany(options);
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    std::vector<const LocalBox*> near;
    for (size_t j = 0; j < boxes.size(); ++j) {
      if (j != i && AabbOverlap(boxes[i], boxes[j], 2.0 * margin)) near.push_back(&boxes[j]);
    }
    const auto hidden = [&](const Eigen::Vector3d& p) {
      return std::any_of(near.begin(), near.end(), [&](const LocalBox* b) { return InsideGrown(*b, p, margin); });
    };
    SampleBoxFaces(boxes[i], options.spacing, 0b111111, static_cast<int32_t>(i),
                   static_cast<int32_t>(design.structure[i].kind), hidden, sink);
  }
  return sink.Take();
}

Result<PointCloud> SampleMepComponents(const bim::DesignModel& design, const DesignSamplingOptions& options) {
  if (Status s = CheckOptions(options); !s) return s.error();
  const Eigen::Vector3d origin = options.origin.value_or(DefaultDesignOrigin(design));
  SampleSink sink(origin, options.max_points);
  for (const bim::DesignComponent& c : design.components) {
    if (!c.start.allFinite() || !c.end.allFinite()) {
      return MakeError(ErrorCode::kInvalidData, ComponentName(c) + ": non-finite start or end");
    }
    if (!UsableSection(c.section)) continue;
    const auto runs = ComponentRuns(c, origin);
    double count = runs.empty() ? BlobSampleCount(c.section, options.spacing) : 0.0;
    for (const auto& [a, b] : runs) count += RunSampleCount(a, b, c.section, options.spacing);
    if (!sink.Admit(count)) return TooMany(options);
  }
  for (size_t i = 0; i < design.components.size(); ++i) {
    const bim::DesignComponent& c = design.components[i];
    if (!UsableSection(c.section)) continue;
    const auto id = static_cast<int32_t>(i);
    const auto label = static_cast<int32_t>(c.kind);
    const auto runs = ComponentRuns(c, origin);
    if (runs.empty()) SampleBlob(c.start - origin, c.section, options.spacing, id, label, sink);
    for (const auto& [a, b] : runs) SampleRun(a, b, c.section, options.spacing, id, label, sink);
  }
  return sink.Take();
}

}  // namespace asbuilt::registration
