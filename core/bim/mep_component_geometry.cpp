#include "core/bim/mep_component_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace asbuilt::bim {
namespace {

using Eigen::Vector3d;

Error Bad(const DesignComponent& c, const std::string& why) {
  std::string who = c.guid.empty() ? c.name : c.guid;
  std::string text = "design component '";
  text += who;
  text += "': ";
  text += why;
  return MakeError(ErrorCode::kInvalidArgument, text);
}

bool SectionOk(const DesignSection& s) {
  if (s.shape == SectionShape::kRound) return std::isfinite(s.radius) && s.radius > 0;
  if (s.shape == SectionShape::kRectangular) {
    return std::isfinite(s.width) && s.width > 0 && std::isfinite(s.height) && s.height > 0;
  }
  return false;
}

bool PortsFinite(const DesignComponent& c) {
  return std::all_of(c.ports.begin(), c.ports.end(), [](const DesignPort& p) {
    return p.position.allFinite() && p.direction.allFinite() && std::abs(p.direction.norm() - 1.0) < 1e-6;
  });
}

StraightPiece Straight(const Vector3d& a, const Vector3d& b, const DesignSection& s) {
  StraightPiece piece{a, b, s, Vector3d::UnitY(), Vector3d::UnitZ()};
  const SectionFrame f = RectangularSectionFrame((b - a).normalized());
  piece.width_axis = f.width;
  piece.height_axis = f.height;
  return piece;
}

Result<ComponentSolids> RoundElbow(const DesignComponent& c) {
  const Vector3d p1 = c.ports[0].position, p2 = c.ports[1].position;
  const Vector3d t1 = -c.ports[0].direction, d2 = c.ports[1].direction;
  const Vector3d side = d2 - d2.dot(t1) * t1;
  if (side.norm() < 1e-6) return Bad(c, "elbow ports are parallel");
  const Vector3d n = side.normalized();
  const double angle = std::acos(std::clamp(t1.dot(d2), -1.0, 1.0));
  double radius = c.bend_radius;
  if (!(radius > 0)) radius = (p2 - p1).norm() / (2.0 * std::sin(0.5 * angle));  // from the chord
  if (!std::isfinite(radius) || radius <= c.section.radius) return Bad(c, "elbow bend radius must exceed the tube radius");
  ComponentSolids solids;
  solids.bends.push_back({p1, t1, p1 + radius * n, t1.cross(n), radius, c.section.radius, angle});
  return solids;
}

Result<ComponentSolids> MitredElbow(const DesignComponent& c) {
  const Vector3d corner = c.start;
  const Vector3d p1 = c.ports[0].position, p2 = c.ports[1].position;
  const Vector3d t1 = -c.ports[0].direction, d2 = c.ports[1].direction;
  const Vector3d axis = t1.cross(d2);
  if (axis.norm() < 1e-6) return Bad(c, "elbow ports are parallel");
  const SectionFrame f1 = RectangularSectionFrame(t1);
  // Half the section across the bend: the first leg runs on past the corner
  // by this much so the two boxes close the outer corner.
  const double across = std::abs(d2.dot(f1.width)) > std::abs(d2.dot(f1.height)) ? 0.5 * c.section.width
                                                                                    : 0.5 * c.section.height;
  if ((p2 - corner).norm() <= across + 1e-6) return Bad(c, "mitred elbow leg is shorter than half the duct");
  const Eigen::AngleAxisd turn(std::acos(std::clamp(t1.dot(d2), -1.0, 1.0)), axis.normalized());
  ComponentSolids solids;
  solids.straights.push_back({p1, corner + across * t1, c.section, f1.width, f1.height});
  solids.straights.push_back({corner + across * d2, p2, c.section, turn * f1.width, turn * f1.height});
  return solids;
}

double StraightDistance(const StraightPiece& s, const Vector3d& p) {
  const Vector3d axis = s.end - s.start;
  const double length = axis.norm();
  const Vector3d d = axis / length;
  const Vector3d rel = p - s.start;
  const double a = rel.dot(d);
  const double over = a < 0 ? -a : (a > length ? a - length : 0.0);
  if (s.section.shape == SectionShape::kRound) return std::hypot(std::abs((rel - a * d).norm() - s.section.radius), over);
  // A closed box: a duct's blanked end, a mitred elbow's outer corner wall.
  const double u = std::abs(rel.dot(s.width_axis)) - 0.5 * s.section.width;
  const double v = std::abs(rel.dot(s.height_axis)) - 0.5 * s.section.height;
  const double w = std::abs(a - 0.5 * length) - 0.5 * length;
  if (u <= 0 && v <= 0 && w <= 0) return std::min({-u, -v, -w});
  return std::sqrt(std::pow(std::max(u, 0.0), 2) + std::pow(std::max(v, 0.0), 2) + std::pow(std::max(w, 0.0), 2));
}

double BendDistance(const BendPiece& b, const Vector3d& p) {
  // Angle of p about the bend axis, measured from the start point.
  const Vector3d x = (b.start - b.centre).normalized();
  const Vector3d y = b.axis.cross(x);
  const Vector3d rel = p - b.centre;
  double phi = std::atan2(rel.dot(y), rel.dot(x));
  if (phi < 0) phi += 2.0 * 3.14159265358979323846;
  // Outside the sweep: the nearer end circle.
  if (phi > b.angle) phi = (phi - b.angle < 2.0 * 3.14159265358979323846 - phi) ? b.angle : 0.0;
  const Vector3d on_line = b.centre + b.bend_radius * (std::cos(phi) * x + std::sin(phi) * y);
  const Vector3d tangent = -std::sin(phi) * x + std::cos(phi) * y;
  const Vector3d off = p - on_line;
  const double along = off.dot(tangent);
  const double radial = (off - along * tangent).norm();
  return std::hypot(radial - b.tube_radius, along);
}

double FrustumDistance(const FrustumPiece& f, const Vector3d& p) {
  const Vector3d axis = f.end - f.start;
  const double length = axis.norm();
  const Vector3d d = axis / length;
  const Vector3d rel = p - f.start;
  const Eigen::Vector2d q(rel.dot(d), (rel - rel.dot(d) * d).norm());
  const Eigen::Vector2d a(0.0, f.radius_start), b(length, f.radius_end);
  const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (q - (a + t * (b - a))).norm();
}

}  // namespace

SectionFrame RectangularSectionFrame(const Vector3d& axis) {
  SectionFrame f;
  const Vector3d w = Vector3d::UnitZ().cross(axis);
  f.width = w.norm() > 0.1 ? Vector3d(w.normalized()) : Vector3d(Vector3d::UnitX());
  f.width = (f.width - f.width.dot(axis) * axis).normalized();
  f.height = axis.cross(f.width);
  return f;
}

Result<ComponentSolids> SolidsOf(const DesignComponent& c) {
  if (!c.start.allFinite() || !c.end.allFinite() || !PortsFinite(c)) return Bad(c, "non-finite geometry or ports");
  if (!SectionOk(c.section)) return Bad(c, "section is missing or not positive");
  const bool round = c.section.shape == SectionShape::kRound;
  ComponentSolids solids;
  switch (c.fitting) {
    case FittingKind::kNone:
      if ((c.end - c.start).norm() < 1e-6) return Bad(c, "segment has zero length");
      solids.straights.push_back(Straight(c.start, c.end, c.section));
      return solids;
    case FittingKind::kElbow:
      if (c.ports.size() != 2) return Bad(c, "an elbow needs two ports");
      return round ? RoundElbow(c) : MitredElbow(c);
    case FittingKind::kTee: {
      if (c.ports.size() != 3) return Bad(c, "a tee needs three ports");
      const DesignSection branch = c.section2.shape == SectionShape::kUnknown ? c.section : c.section2;
      if (!SectionOk(branch) || branch.shape != c.section.shape) return Bad(c, "tee branch section is invalid");
      solids.straights.push_back(Straight(c.ports[0].position, c.ports[1].position, c.section));
      solids.straights.push_back(Straight(c.start, c.ports[2].position, branch));
      for (const StraightPiece& s : solids.straights) {
        if ((s.end - s.start).norm() < 1e-6) return Bad(c, "tee run or branch has zero length");
      }
      return solids;
    }
    case FittingKind::kReducer:
      if (c.ports.size() != 2) return Bad(c, "a reducer needs two ports");
      if (!round || c.section2.shape != SectionShape::kRound || !SectionOk(c.section2)) {
        return Bad(c, "only round concentric reducers are supported");
      }
      if ((c.ports[1].position - c.ports[0].position).norm() < 1e-6) return Bad(c, "reducer has zero length");
      solids.frustums.push_back({c.ports[0].position, c.ports[1].position, c.section.radius, c.section2.radius});
      return solids;
    case FittingKind::kOther:
      break;
  }
  return Bad(c, "fittings other than elbows, tees and reducers have no solid here");
}

Eigen::AlignedBox3d BoundsOf(const ComponentSolids& solids) {
  Eigen::AlignedBox3d box;
  // A disc of radius r perpendicular to unit d spans r sqrt(1 - d_i^2) along axis i.
  const auto disc = [&](const Vector3d& centre, const Vector3d& d, double r) {
    const Vector3d reach = r * (Vector3d::Ones() - d.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    box.extend(Vector3d(centre - reach));
    box.extend(Vector3d(centre + reach));
  };
  for (const auto& s : solids.straights) {
    const Vector3d d = (s.end - s.start).normalized();
    if (s.section.shape == SectionShape::kRound) {
      disc(s.start, d, s.section.radius);
      disc(s.end, d, s.section.radius);
      continue;
    }
    for (const Vector3d& at : {s.start, s.end}) {
      for (double u : {-0.5, 0.5}) {
        for (double v : {-0.5, 0.5}) {
          box.extend(Vector3d(at + u * s.section.width * s.width_axis + v * s.section.height * s.height_axis));
        }
      }
    }
  }
  for (const auto& b : solids.bends) {
    const Vector3d x = b.start - b.centre;
    constexpr int kSteps = 32;
    const double chord = b.bend_radius * (1.0 - std::cos(0.5 * b.angle / kSteps));
    for (int k = 0; k <= kSteps; ++k) {
      const Eigen::AngleAxisd turn(b.angle * k / kSteps, b.axis);
      const Vector3d at = b.centre + turn * x;
      const Vector3d pad = Vector3d::Constant(b.tube_radius + chord);
      box.extend(Vector3d(at - pad));
      box.extend(Vector3d(at + pad));
    }
  }
  for (const auto& f : solids.frustums) {
    const Vector3d d = (f.end - f.start).normalized();
    disc(f.start, d, f.radius_start);
    disc(f.end, d, f.radius_end);
  }
  return box;
}

double DistanceToSolids(const ComponentSolids& solids, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : solids.straights) best = std::min(best, StraightDistance(s, p));
  for (const auto& b : solids.bends) best = std::min(best, BendDistance(b, p));
  for (const auto& f : solids.frustums) best = std::min(best, FrustumDistance(f, p));
  return best;
}

}  // namespace asbuilt::bim
