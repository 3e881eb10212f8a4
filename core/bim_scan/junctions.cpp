#include "core/bim_scan/junctions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "core/catalog/fitting_dimensions.h"

namespace asbuilt::bim_scan {

namespace {

using Eigen::Vector3d;

constexpr double kPriorSearch = 0.6;  // m: as-built fittings lie within the design's deviations of theirs

bool Alive(const StraightPiece& p) { return p.t1 - p.t0 > 0.02; }
Vector3d EndPoint(const StraightPiece& p, int side) { return p.At(side == 1 ? p.t1 : p.t0); }
Vector3d Outward(const StraightPiece& p, int side) { return side == 1 ? p.direction : Vector3d(-p.direction); }
double Mismatch(double a, double b) { return std::abs(a - b) / std::max({a, b, 1e-9}); }

// Closest points of the lines p1 + s d1 and p2 + u d2 (unit directions).
bool ClosestParams(const Vector3d& p1, const Vector3d& d1, const Vector3d& p2, const Vector3d& d2, double* s,
                   double* u) {
  const double b = d1.dot(d2);
  const double denom = 1.0 - b * b;
  if (denom < 1e-6) return false;
  const Vector3d w = p1 - p2;
  const double d = d1.dot(w), e = d2.dot(w);
  *s = (b * e - d) / denom;
  *u = (e - b * d) / denom;
  return true;
}

bool SameSection(const StraightPiece& a, const StraightPiece& b, double rel) {
  if (a.kind != b.kind) return false;
  if (!a.is_duct()) return Mismatch(a.radius, b.radius) < rel;
  return Mismatch(a.width, b.width) < rel && Mismatch(a.height, b.height) < rel;
}

// Lateral offset of b's axis from a's (perpendicular to a's direction).
Vector3d Lateral(const StraightPiece& a, const StraightPiece& b) {
  const Vector3d d = b.point - a.point;
  return d - d.dot(a.direction) * a.direction;
}

// Two duct pieces on one duct: parallel, one bottom, a side in common
// (a piece seen from one side only may be narrower than the duct).
bool ShareDuctSide(const StraightPiece& a, const StraightPiece& b) {
  if (std::abs(a.direction.dot(b.direction)) < 0.999 || Mismatch(a.width, b.width) > 0.3) return false;
  if (std::abs((a.point.z() - 0.5 * a.height) - (b.point.z() - 0.5 * b.height)) > 0.03) return false;
  if (Mismatch(a.height, b.height) > 0.15) return false;
  const double dw = Lateral(a, b).dot(a.width_axis);
  const double a_lo = -0.5 * a.width, a_hi = 0.5 * a.width;
  const double b_lo = dw - 0.5 * b.width, b_hi = dw + 0.5 * b.width;
  return std::abs(a_lo - b_lo) < 0.03 || std::abs(a_hi - b_hi) < 0.03;
}

bool Mergeable(const StraightPiece& a, const StraightPiece& b, double tol) {
  if (a.kind != b.kind) return false;
  if (a.is_duct()) return ShareDuctSide(a, b);
  if (!SameSection(a, b, 0.12) || std::abs(a.direction.dot(b.direction)) < 0.9995) return false;
  return Lateral(a, b).norm() <= 0.3 * std::min(a.HalfSize(), b.HalfSize()) + tol;
}

// b into a: the union of the extents; the section of the better seen one.
void Absorb(StraightPiece& a, StraightPiece& b, double lo, double hi) {
  a.t0 = std::min(a.t0, lo);
  a.t1 = std::max(a.t1, hi);
  a.inliers += b.inliers;
  if (b.coverage > a.coverage) {
    a.point += Lateral(a, b);
    a.width = b.width;
    a.height = b.height;
    a.radius = b.radius;
    a.width_axis = b.width_axis;
    a.rms = b.rms;
    a.coverage = b.coverage;
  }
  b.t1 = b.t0;
}

// Pieces of one run cut by a shadow (or seen from two sides): one piece.
void MergeShadowed(std::vector<StraightPiece>& pieces, double tol) {
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t a = 0; a < pieces.size() && !changed; ++a) {
      for (size_t b = a + 1; b < pieces.size() && !changed; ++b) {
        StraightPiece& A = pieces[a];
        StraightPiece& B = pieces[b];
        if (!Alive(A) || !Alive(B) || !Mergeable(A, B, tol)) continue;
        const double b0 = A.Param(EndPoint(B, 0)), b1 = A.Param(EndPoint(B, 1));
        const double lo = std::min(b0, b1), hi = std::max(b0, b1);
        if (std::max(lo - A.t1, A.t0 - hi) > 1.5) continue;
        Absorb(A, B, lo, hi);
        changed = true;
      }
    }
  }
}

struct TeeHit {
  int run = -1, branch = -1, side = 0;
  double s = 0.0;  // run parameter of the branch axis
  double cost = 0.0;
  Vector3d centre = Vector3d::Zero();
};

std::optional<TeeHit> TeeAt(const std::vector<StraightPiece>& pieces, int a, int b, int side, double tol) {
  const StraightPiece& A = pieces[static_cast<size_t>(a)];
  const StraightPiece& B = pieces[static_cast<size_t>(b)];
  if (A.kind != B.kind || std::abs(A.direction.dot(B.direction)) > 0.707) return std::nullopt;
  if (B.HalfSize() > 1.15 * A.HalfSize()) return std::nullopt;  // a branch is not larger than its run
  double s = 0.0, u = 0.0;
  if (!ClosestParams(A.point, A.direction, B.point, B.direction, &s, &u)) return std::nullopt;
  const Vector3d P = A.At(s), Q = B.At(u);
  const Vector3d across = (B.direction - B.direction.dot(A.direction) * A.direction).normalized();
  const double hA = A.HalfAcross(across);
  if ((P - Q).norm() > 0.5 * hA + tol) return std::nullopt;
  const double delta = (Q - EndPoint(B, side)).dot(Outward(B, side));
  // The branch's cylinder often runs on into the run's surface, up to its axis.
  if (delta < -0.5 * hA || delta > hA + 3.0 * B.HalfSize() + 0.3) return std::nullopt;
  // The run must continue past the branch's sides: a square duct elbow's
  // outer face runs to the corner, exactly the branch's half width past its axis.
  const double margin = B.HalfAcross(A.direction) + std::max(0.03, 0.25 * B.HalfSize());
  if (s - A.t0 < margin || A.t1 - s < margin) return std::nullopt;
  return TeeHit{a, b, side, s, std::abs(delta - hA) + (P - Q).norm(), 0.5 * (P + Q)};
}

using Used = std::vector<std::array<bool, 2>>;

std::optional<TeeHit> BestTee(const std::vector<StraightPiece>& pieces, const Used& used, double tol) {
  std::optional<TeeHit> best;
  const int n = static_cast<int>(pieces.size());
  for (int b = 0; b < n; ++b) {
    if (!Alive(pieces[static_cast<size_t>(b)])) continue;
    for (int side = 0; side < 2; ++side) {
      if (used[static_cast<size_t>(b)][static_cast<size_t>(side)]) continue;
      for (int a = 0; a < n; ++a) {
        if (a == b || !Alive(pieces[static_cast<size_t>(a)])) continue;
        auto hit = TeeAt(pieces, a, b, side, tol);
        if (hit && (!best || hit->cost < best->cost)) best = hit;
      }
    }
  }
  return best;
}

std::vector<Junction> SplitAtTees(std::vector<StraightPiece>& pieces, Used& used, double tol) {
  std::vector<Junction> tees;
  while (auto hit = BestTee(pieces, used, tol)) {
    StraightPiece second = pieces[static_cast<size_t>(hit->run)];
    second.t0 = hit->s;
    pieces[static_cast<size_t>(hit->run)].t1 = hit->s;
    pieces.push_back(second);
    used.push_back({true, used[static_cast<size_t>(hit->run)][1]});
    used[static_cast<size_t>(hit->run)][1] = true;
    used[static_cast<size_t>(hit->branch)][static_cast<size_t>(hit->side)] = true;
    Junction j;
    j.kind = bim::FittingKind::kTee;
    j.centre = hit->centre;
    j.pieces = {hit->run, static_cast<int>(pieces.size()) - 1, hit->branch};
    tees.push_back(std::move(j));
  }
  return tees;
}

struct PairHit {
  int a = -1, sa = 0, b = -1, sb = 0;
  bim::FittingKind kind = bim::FittingKind::kElbow;
  double cost = 0.0;
  Vector3d centre = Vector3d::Zero();
};

std::optional<PairHit> PairAt(const std::vector<StraightPiece>& pieces, int a, int sa, int b, int sb, double tol) {
  const StraightPiece& A = pieces[static_cast<size_t>(a)];
  const StraightPiece& B = pieces[static_cast<size_t>(b)];
  if (A.kind != B.kind) return std::nullopt;
  const Vector3d Ei = EndPoint(A, sa), oi = Outward(A, sa), Ej = EndPoint(B, sb), oj = Outward(B, sb);
  const double ha = A.HalfSize(), hb = B.HalfSize();
  const double dot = oi.dot(oj);
  if (dot < -0.985) {  // facing: a reducer when the sizes differ
    if (Mismatch(ha, hb) < 0.12) return std::nullopt;
    const Vector3d d = Ej - Ei;
    const double gap = d.dot(oi);
    if ((d - gap * oi).norm() > std::abs(ha - hb) + tol + 0.02) return std::nullopt;
    if (gap < -0.05 || gap > 4.0 * std::max(ha, hb) + 0.3) return std::nullopt;
    return PairHit{a, sa, b, sb, bim::FittingKind::kReducer, gap, 0.5 * (Ei + Ej)};
  }
  if (dot > 0.985 || Mismatch(ha, hb) > 0.25) return std::nullopt;
  double s = 0.0, u = 0.0;
  if (!ClosestParams(Ei, oi, Ej, oj, &s, &u)) return std::nullopt;
  const double reach_a = 6.0 * ha + 0.3, reach_b = 6.0 * hb + 0.3;
  // A duct's outer face runs to the corner of a square elbow: its end may
  // lie past the centre by the other leg's half size.
  if (s < -hb - 0.05 || u < -ha - 0.05 || s > reach_a || u > reach_b) return std::nullopt;
  const Vector3d P = Ei + s * oi, Q = Ej + u * oj;
  if ((P - Q).norm() > 0.5 * std::min(ha, hb) + tol + 0.02) return std::nullopt;
  return PairHit{a, sa, b, sb, bim::FittingKind::kElbow, std::max(s, 0.0) + std::max(u, 0.0), 0.5 * (P + Q)};
}

std::vector<Junction> PairEnds(const std::vector<StraightPiece>& pieces, Used& used, double tol) {
  std::vector<PairHit> hits;
  const int n = static_cast<int>(pieces.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (!Alive(pieces[static_cast<size_t>(a)]) || !Alive(pieces[static_cast<size_t>(b)])) continue;
      for (int sa = 0; sa < 2; ++sa) {
        for (int sb = 0; sb < 2; ++sb) {
          if (auto h = PairAt(pieces, a, sa, b, sb, tol)) hits.push_back(*h);
        }
      }
    }
  }
  std::sort(hits.begin(), hits.end(), [](const PairHit& x, const PairHit& y) { return x.cost < y.cost; });
  std::vector<Junction> out;
  for (const PairHit& h : hits) {
    auto& ua = used[static_cast<size_t>(h.a)][static_cast<size_t>(h.sa)];
    auto& ub = used[static_cast<size_t>(h.b)][static_cast<size_t>(h.sb)];
    if (ua || ub) continue;
    ua = ub = true;
    Junction j;
    j.kind = h.kind;
    j.centre = h.centre;
    j.pieces = {h.a, h.b};
    out.push_back(std::move(j));
  }
  return out;
}

// The unit direction from the centre along a leg (towards its far end).
Vector3d LegDirection(const StraightPiece& p, const Vector3d& centre) {
  const double tc = p.Param(centre);
  return std::abs(p.t1 - tc) >= std::abs(p.t0 - tc) ? p.direction : Vector3d(-p.direction);
}

double MeanNorm(const std::vector<Vector3d>& v) {
  double s = 0.0;
  for (const Vector3d& x : v) s += x.norm();
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

void ElbowOffsets(Junction& j, const std::vector<StraightPiece>& pieces, const MepPriors& priors) {
  const StraightPiece& A = pieces[static_cast<size_t>(j.pieces[0])];
  const StraightPiece& B = pieces[static_cast<size_t>(j.pieces[1])];
  const Vector3d da = LegDirection(A, j.centre), db = LegDirection(B, j.centre);
  const double bend = std::numbers::pi - std::acos(std::clamp(da.dot(db), -1.0, 1.0));
  const double half = std::max(A.HalfSize(), B.HalfSize());
  const FittingPrior* prior = NearestFitting(priors, j.kind, A.is_duct(), j.centre, half, kPriorSearch);
  double la = 0.0, lb = 0.0;
  if (prior && prior->bend_radius > 0.0) {
    la = lb = prior->bend_radius * std::tan(0.5 * bend);
  } else if (prior) {
    la = lb = MeanNorm(prior->port_offsets);
  } else if (A.is_duct()) {  // a square-throat corner: each leg ends at the other's side
    la = B.HalfAcross(da);
    lb = A.HalfAcross(db);
  } else {
    const auto bw = catalog::ButtWeldFittingFor(2.0 * A.radius);
    const double radius = bw ? bw->lr_elbow_radius_m : 3.0 * A.radius;
    la = lb = radius * std::tan(0.5 * bend);
  }
  j.from_design = prior != nullptr;
  j.leg_offsets = {la, lb};
}

void TeeOffsets(Junction& j, const std::vector<StraightPiece>& pieces, const MepPriors& priors) {
  const StraightPiece& run = pieces[static_cast<size_t>(j.pieces[0])];
  const StraightPiece& branch = pieces[static_cast<size_t>(j.pieces[2])];
  const FittingPrior* prior = NearestFitting(priors, j.kind, run.is_duct(), j.centre, run.HalfSize(), kPriorSearch);
  double l_run = 0.0, l_branch = 0.0;
  if (prior && prior->port_offsets.size() >= 3) {
    // The run's ports are the two most nearly opposite.
    const auto& p = prior->port_offsets;
    size_t bi = 0;
    double best = 2.0;
    for (size_t k = 0; k < p.size(); ++k) {
      for (size_t m = k + 1; m < p.size(); ++m) {
        const double c = p[k].normalized().dot(p[m].normalized());
        if (c < best) {
          best = c;
          l_run = 0.5 * (p[k].norm() + p[m].norm());
          bi = 3 - k - m;  // the remaining one of the first three
        }
      }
    }
    l_branch = p[std::min(bi, p.size() - 1)].norm();
  } else if (run.is_duct()) {
    l_run = branch.HalfAcross(run.direction);
    l_branch = run.HalfAcross(branch.direction);
  } else {
    const auto bw = catalog::ButtWeldFittingFor(2.0 * run.radius);
    l_run = l_branch = bw ? bw->tee_centre_to_end_m : 0.02 + 1.44 * run.radius;
  }
  j.from_design = prior != nullptr;
  j.leg_offsets = {l_run, l_run, l_branch};
}

void ReducerOffsets(Junction& j, const std::vector<StraightPiece>& pieces, const MepPriors& priors) {
  const StraightPiece& A = pieces[static_cast<size_t>(j.pieces[0])];
  const StraightPiece& B = pieces[static_cast<size_t>(j.pieces[1])];
  const double half = std::max(A.HalfSize(), B.HalfSize());
  const FittingPrior* prior = NearestFitting(priors, j.kind, A.is_duct(), j.centre, half, kPriorSearch);
  j.from_design = prior != nullptr;
  const double l = prior ? MeanNorm(prior->port_offsets) : 0.0;
  j.leg_offsets.clear();
  for (const int k : j.pieces) {
    const StraightPiece& p = pieces[static_cast<size_t>(k)];
    const double tc = p.Param(j.centre);
    const double seen = std::min(std::abs(p.t0 - tc), std::abs(p.t1 - tc));
    j.leg_offsets.push_back(prior ? l : seen);
  }
}

// Sets each leg's end at the centre to the leg offset: trimmed where the
// piece runs on into the fitting, extended where it stops short by less
// than kMaxExtension (the cylinder or face fit loses the last centimetres
// before a fitting; a longer gap is a shadow and stays unseen). Sets the
// reach of the fitting's surface.
constexpr double kMaxExtension = 0.1;

void TrimLegs(Junction& j, std::vector<StraightPiece>& pieces, double tol) {
  j.reach = 0.0;
  for (size_t k = 0; k < j.pieces.size(); ++k) {
    StraightPiece& p = pieces[static_cast<size_t>(j.pieces[k])];
    const double tc = p.Param(j.centre);
    const double l = j.leg_offsets[k];
    if (p.direction.dot(LegDirection(p, j.centre)) > 0) {
      const double target = tc + l;
      if (p.t0 < target || p.t0 - target < kMaxExtension) p.t0 = target;
    } else {
      const double target = tc - l;
      if (p.t1 > target || target - p.t1 < kMaxExtension) p.t1 = target;
    }
    const double half_diagonal = p.is_duct() ? 0.5 * std::hypot(p.width, p.height) : p.radius;
    j.reach = std::max(j.reach, std::hypot(l, half_diagonal) + tol);
  }
}

}  // namespace

std::vector<Junction> FindJunctions(std::vector<StraightPiece>& pieces, const MepPriors& priors, double tolerance) {
  MergeShadowed(pieces, tolerance);
  Used used(pieces.size(), {false, false});
  std::vector<Junction> junctions = SplitAtTees(pieces, used, tolerance);
  std::vector<Junction> pairs = PairEnds(pieces, used, tolerance);
  junctions.insert(junctions.end(), pairs.begin(), pairs.end());
  for (Junction& j : junctions) {
    if (j.kind == bim::FittingKind::kTee) {
      TeeOffsets(j, pieces, priors);
    } else if (j.kind == bim::FittingKind::kElbow) {
      ElbowOffsets(j, pieces, priors);
    } else {
      ReducerOffsets(j, pieces, priors);
    }
    TrimLegs(j, pieces, tolerance);
  }
  // A fitting whose legs were all trimmed away (short pieces, a wrong pair)
  // has nothing seen to stand on: its points stay with whatever else they are.
  std::erase_if(junctions, [&](const Junction& j) {
    return std::none_of(j.pieces.begin(), j.pieces.end(),
                        [&](int k) { return Alive(pieces[static_cast<size_t>(k)]); });
  });
  return junctions;
}

}  // namespace asbuilt::bim_scan
