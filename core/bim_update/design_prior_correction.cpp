#include "core/bim_update/design_prior_correction.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "core/bim_update/run_axis.h"

namespace asbuilt::bim {
namespace {

bool IsSegment(DesignKind k) { return k == DesignKind::kPipeSegment || k == DesignKind::kDuctSegment; }

// Weighted candidate positions of one segment end along its axis.
struct EndVotes {
  double sum = 0.0;
  double weight = 0.0;
  int corrections = 0;
  double seen = 0.0;  // the seen end, used when no correction came
  void Add(double t, double w) {
    sum += w * t;
    weight += w;
  }
  double Value() const { return weight > 0 ? sum / weight : seen; }
};

struct SegmentState {
  std::optional<RunAxis> axis;
  EndVotes start, end;  // design start / end side
};

// The design segment's end nearest to a point: 0 = start, 1 = end.
int NearEnd(const DesignComponent& s, const Eigen::Vector3d& x) {
  return (s.start - x).norm() <= (s.end - x).norm() ? 0 : 1;
}

// Unit direction from a fitting centre `c` into the segment (away from the fitting).
Eigen::Vector3d AwayFrom(const RunAxis& a, const Eigen::Vector3d& c) {
  const double mid = 0.5 * (a.t_min + a.t_max);
  return (a.At(mid) - c).dot(a.direction) >= 0 ? a.direction : Eigen::Vector3d(-a.direction);
}

class Corrector {
 public:
  Corrector(const DesignModel& d, const AsBuiltModel& m, const MatchResult& match, const CorrectionOptions& o)
      : design_(d), scan_(m), match_(match), options_(o), adjacency_(DesignNeighbours(d)),
        state_(d.components.size()) {}

  CorrectionResult Run() {
    FitAxes();
    for (size_t f = 0; f < design_.components.size(); ++f)
      if (!IsSegment(design_.components[f].kind) && match_.design[f].confidence > 0) CorrectAt(static_cast<int>(f));
    return Collect();
  }

 private:
  void FitAxes() {
    for (size_t d = 0; d < design_.components.size(); ++d) {
      const DesignComponent& c = design_.components[d];
      const ComponentMatch& cm = match_.design[d];
      if (!IsSegment(c.kind) || cm.segments.empty()) continue;
      SegmentState& st = state_[d];
      st.axis = FitRunAxis(scan_.segments, cm.segments, c.end - c.start);
      // A scanned pipe shared with collinear design segments runs past this
      // one's ends: its seen extent is only this segment's stretch of it.
      bool shared = false;
      for (int piece : cm.segments) shared = shared || match_.designs_of_segment[static_cast<size_t>(piece)].size() > 1;
      if (shared) {
        double a = st.axis->Param(c.start), b = st.axis->Param(c.end);
        if (a > b) std::swap(a, b);
        st.axis->t_min = std::max(st.axis->t_min, a);
        st.axis->t_max = std::min(st.axis->t_max, b);
        if (st.axis->t_min >= st.axis->t_max) std::swap(st.axis->t_min, st.axis->t_max);
      }
      st.start.seen = st.axis->t_min;
      st.end.seen = st.axis->t_max;
    }
  }

  // The fitting's neighbouring segments that have an as-built axis.
  std::vector<int> SeenNeighbours(int f) const {
    std::vector<int> out;
    for (int nb : adjacency_[static_cast<size_t>(f)])
      if (IsSegment(design_.components[static_cast<size_t>(nb)].kind) && state_[static_cast<size_t>(nb)].axis)
        out.push_back(nb);
    return out;
  }

  // Design centre-to-port distance of fitting f towards segment s (the
  // segment's design end coincides with the fitting's port).
  double DesignReach(int f, int s) const {
    const DesignComponent& fc = design_.components[static_cast<size_t>(f)];
    const DesignComponent& sc = design_.components[static_cast<size_t>(s)];
    return std::min((sc.start - fc.start).norm(), (sc.end - fc.start).norm());
  }

  Eigen::Vector3d DesignAway(int f, int s) const {
    const DesignComponent& fc = design_.components[static_cast<size_t>(f)];
    const DesignComponent& sc = design_.components[static_cast<size_t>(s)];
    const Eigen::Vector3d mid = 0.5 * (sc.start + sc.end);
    return (mid - fc.start).normalized();
  }

  // A corrected position for the end of `segment` that meets fitting `f`
  // (which end: the one the design puts at the fitting).
  void Vote(int segment, int f, const Eigen::Vector3d& end_point, double weight) {
    SegmentState& st = state_[static_cast<size_t>(segment)];
    const DesignComponent& sc = design_.components[static_cast<size_t>(segment)];
    const int side = NearEnd(sc, design_.components[static_cast<size_t>(f)].start);
    EndVotes& votes = side == 0 ? st.start : st.end;
    votes.Add(st.axis->Param(end_point), weight);
    ++votes.corrections;
  }

  void Place(int f, const Eigen::Vector3d& centre) {
    centres_.push_back({f, centre});
  }

  void CorrectAt(int f) {
    const DesignComponent& fc = design_.components[static_cast<size_t>(f)];
    const std::vector<int> seen = SeenNeighbours(f);
    const double w = match_.design[static_cast<size_t>(f)].confidence;
    if (fc.fitting == FittingKind::kTee && seen.size() >= 2) return CorrectTee(f, seen, w);
    if (seen.size() != 2) return PlaceFromScan(f);
    const RunAxis& a = *state_[static_cast<size_t>(seen[0])].axis;
    const RunAxis& b = *state_[static_cast<size_t>(seen[1])].axis;
    const double cos_ab = std::abs(a.direction.dot(b.direction));
    if (cos_ab < std::cos(5.0 * std::numbers::pi / 180.0)) return CorrectBend(f, seen, w);
    CorrectInline(f, seen, w);  // reducer, coupling, straight fitting
  }

  void CorrectBend(int f, const std::vector<int>& seen, double w) {
    const RunAxis& a = *state_[static_cast<size_t>(seen[0])].axis;
    const RunAxis& b = *state_[static_cast<size_t>(seen[1])].axis;
    const Eigen::Vector3d c = LinesMidpoint(a.point, a.direction, b.point, b.direction, nullptr, nullptr);
    const Eigen::Vector3d ua = AwayFrom(a, c), ub = AwayFrom(b, c);
    // Same bend radius at a different angle: the reach scales with tan(theta/2).
    const double theta = std::acos(std::clamp(-ua.dot(ub), -1.0, 1.0));
    const double theta_d =
        std::acos(std::clamp(-DesignAway(f, seen[0]).dot(DesignAway(f, seen[1])), -1.0, 1.0));
    double scale = 1.0;
    if (theta_d > 1e-3 && std::abs(theta - theta_d) > 2.0 * std::numbers::pi / 180.0)
      scale = std::tan(0.5 * theta) / std::tan(0.5 * theta_d);
    Vote(seen[0], f, c + ua * DesignReach(f, seen[0]) * scale, w * a.confidence);
    Vote(seen[1], f, c + ub * DesignReach(f, seen[1]) * scale, w * b.confidence);
    Place(f, c);
  }

  void CorrectTee(int f, const std::vector<int>& seen, double w) {
    // The run: the most nearly parallel pair; the branch: the other one.
    int r0 = -1, r1 = -1;
    double best = -1.0;
    for (size_t i = 0; i < seen.size(); ++i)
      for (size_t j = i + 1; j < seen.size(); ++j) {
        const double cij = std::abs(state_[static_cast<size_t>(seen[i])].axis->direction.dot(
            state_[static_cast<size_t>(seen[j])].axis->direction));
        if (cij > best) { best = cij; r0 = static_cast<int>(i); r1 = static_cast<int>(j); }
      }
    const bool has_run_pair = best > std::cos(5.0 * std::numbers::pi / 180.0);
    std::vector<int> run, branch;
    for (size_t i = 0; i < seen.size(); ++i) {
      const bool in_run = has_run_pair && (static_cast<int>(i) == r0 || static_cast<int>(i) == r1);
      (in_run ? run : branch).push_back(seen[i]);
    }
    if (!has_run_pair) {
      // Two seen: one run piece and the branch. Which is which by the design.
      run.clear();
      branch.clear();
      const Eigen::Vector3d d0 = DesignAway(f, seen[0]), d1 = DesignAway(f, seen[1]);
      if (std::abs(d0.dot(d1)) > 0.5 || seen.size() != 2) return PlaceFromScan(f);
      const bool first_is_branch = IsDesignBranch(f, seen[0]);
      run.push_back(first_is_branch ? seen[1] : seen[0]);
      branch.push_back(first_is_branch ? seen[0] : seen[1]);
    }
    if (branch.empty()) return PlaceFromScan(f);  // both run pieces but no branch: centre unknown
    const RunAxis& ra = *state_[static_cast<size_t>(run[0])].axis;
    Eigen::Vector3d run_point = ra.point, run_dir = ra.direction;
    if (run.size() == 2) {
      const RunAxis& rb = *state_[static_cast<size_t>(run[1])].axis;
      const Eigen::Vector3d db = rb.direction.dot(run_dir) >= 0 ? rb.direction : Eigen::Vector3d(-rb.direction);
      const double wa = ra.confidence + 1e-6, wb = rb.confidence + 1e-6;
      run_dir = (wa * run_dir + wb * db).normalized();
      run_point = (wa * ra.point + wb * rb.point) / (wa + wb);
    }
    const RunAxis& ba = *state_[static_cast<size_t>(branch[0])].axis;
    double s = 0.0;
    LinesMidpoint(run_point, run_dir, ba.point, ba.direction, &s, nullptr);
    const Eigen::Vector3d c = run_point + s * run_dir;  // on the run axis
    for (int seg : run) {
      const RunAxis& ax = *state_[static_cast<size_t>(seg)].axis;
      Vote(seg, f, c + AwayFrom(ax, c) * DesignReach(f, seg), w * ax.confidence);
    }
    Vote(branch[0], f, c + AwayFrom(ba, c) * DesignReach(f, branch[0]), w * ba.confidence);
    Place(f, c);
  }

  // The design neighbour of tee f that is its branch: the one not parallel to another neighbour.
  bool IsDesignBranch(int f, int s) const {
    const Eigen::Vector3d ds = DesignAway(f, s);
    for (int nb : adjacency_[static_cast<size_t>(f)]) {
      if (nb == s || !IsSegment(design_.components[static_cast<size_t>(nb)].kind)) continue;
      if (std::abs(DesignAway(f, nb).dot(ds)) > 0.9) return false;
    }
    return true;
  }

  void CorrectInline(int f, const std::vector<int>& seen, double w) {
    // Coaxial pieces: the fitting sits in the gap between their facing seen
    // ends (or at the scanned fitting's centre when it was seen).
    const RunAxis& a = *state_[static_cast<size_t>(seen[0])].axis;
    const RunAxis& b = *state_[static_cast<size_t>(seen[1])].axis;
    const Eigen::Vector3d design_c = design_.components[static_cast<size_t>(f)].start;
    auto facing = [&](const RunAxis& x) {
      const Eigen::Vector3d p0 = x.At(x.t_min), p1 = x.At(x.t_max);
      return (p0 - design_c).norm() < (p1 - design_c).norm() ? p0 : p1;
    };
    Eigen::Vector3d c = 0.5 * (facing(a) + facing(b));
    // A seen fitting's own extent places it; the gap's mid point is only as
    // good as the seen ends (half weight).
    double trust = 0.5;
    const int scanned = match_.design[static_cast<size_t>(f)].fitting;
    if (scanned >= 0) {
      const Eigen::Vector3d x = scan_.fittings[static_cast<size_t>(scanned)].centre;
      c = a.point + a.direction * a.Param(x);
      trust = 1.0;
    }
    Vote(seen[0], f, c + AwayFrom(a, c) * DesignReach(f, seen[0]), trust * w * a.confidence);
    Vote(seen[1], f, c + AwayFrom(b, c) * DesignReach(f, seen[1]), trust * w * b.confidence);
    Place(f, c);
  }

  void PlaceFromScan(int f) {
    const int scanned = match_.design[static_cast<size_t>(f)].fitting;
    if (scanned >= 0) centres_.push_back({f, scan_.fittings[static_cast<size_t>(scanned)].centre, false});
  }

  // True when the design joins segment `segment` to another component at
  // its start (side 0) or end (side 1).
  bool JoinedAt(int segment, int side) const {
    const DesignComponent& s = design_.components[static_cast<size_t>(segment)];
    const Eigen::Vector3d end = side == 0 ? s.start : s.end;
    const double tolerance = 0.5 * (s.end - s.start).norm();
    for (int nb : adjacency_[static_cast<size_t>(segment)]) {
      const DesignComponent& n = design_.components[static_cast<size_t>(nb)];
      const double gap = std::min({(n.start - end).norm(), (n.end - end).norm()});
      if (gap < tolerance && NearEnd(s, (n.start - end).norm() < (n.end - end).norm() ? n.start : n.end) == side)
        return true;
    }
    return false;
  }

  // The axis parameters of the segment's two ends. Corrected ends are
  // theirs. An end no fitting corrected is where the scan stopped seeing
  // the pipe: short of its true end when the rest is hidden, or past it
  // when the scanned pipe runs on into a neighbour the scan did not
  // separate. The prior is the design's length from the other end when
  // that one was corrected, else the design end on the as-built axis. The
  // seen end stands within [-kShort, +kLong] of the prior (the pipe was
  // installed a little shorter or longer than designed); beyond, the prior
  // does. An open end (nothing joined there in the design) keeps a seen
  // end beyond the prior: the pipe may really run on.
  std::pair<double, double> EndParams(int d) const {
    constexpr double kShort = 0.3, kLong = 0.5;
    const SegmentState& st = state_[static_cast<size_t>(d)];
    const DesignComponent& dc = design_.components[static_cast<size_t>(d)];
    const RunAxis& a = *st.axis;
    double t[2] = {st.start.Value(), st.end.Value()};
    const EndVotes* votes[2] = {&st.start, &st.end};
    const double length = (dc.end - dc.start).norm();
    for (int side = 0; side < 2; ++side) {
      if (votes[side]->weight > 0) continue;
      const int other = 1 - side;
      const double sign = side == 0 ? -1.0 : 1.0;  // outward along the axis
      const double prior = votes[other]->weight > 0 ? t[other] + sign * length
                                                    : a.Param(side == 0 ? dc.start : dc.end);
      const double beyond = sign * (t[side] - prior);  // > 0: seen past the prior
      const bool joined = JoinedAt(d, side);
      if (beyond < -kShort || (joined && beyond > kLong)) t[side] = prior;
    }
    return {t[0], t[1]};
  }

  // The design's height kept for a scanned duct whose height differs: the
  // scanned axis is the middle of the scanned height, and it is the bottom
  // the scan saw, so the axis moves to the middle of the design's height
  // above that bottom.
  static void KeepSeenBottom(const DesignSection& scanned, const DesignSection& design, CorrectedComponent* c) {
    const Eigen::Vector3d axis = c->end - c->start;
    if (c->width_axis.isZero() || axis.norm() <= 0) return;
    Eigen::Vector3d up = axis.normalized().cross(c->width_axis).normalized();
    if (up.z() < 0) up = -up;
    if (up.z() < 0.7) return;  // not a horizontal duct: no bottom to keep
    const double dh = scanned.height - design.height;
    if (std::abs(dh) < 0.005) return;
    c->start -= 0.5 * dh * up;
    c->end -= 0.5 * dh * up;
  }

  CorrectedComponent Segment(size_t d) const {
    const DesignComponent& dc = design_.components[d];
    const SegmentState& st = state_[d];
    CorrectedComponent out;
    out.present = true;
    out.placed = true;
    const RunAxis& a = *st.axis;
    const auto [t_start, t_end] = EndParams(static_cast<int>(d));
    out.start = a.At(t_start);
    out.end = a.At(t_end);
    out.confidence = match_.design[d].confidence;
    out.corrections = st.start.corrections + st.end.corrections;
    // Section: inlier-weighted mean of the pieces', snapped to the design's when it agrees.
    double wsum = 0.0, r = 0.0, w = 0.0, h = 0.0;
    for (int p : match_.design[d].segments) {
      const AsBuiltSegment& s = scan_.segments[static_cast<size_t>(p)];
      const double k = static_cast<double>(std::max<int64_t>(s.inliers, 1));
      r += k * s.section.radius;
      w += k * s.section.width;
      h += k * s.section.height;
      wsum += k;
      if (out.width_axis.isZero()) out.width_axis = s.width_axis;
    }
    DesignSection scanned = scan_.segments[static_cast<size_t>(match_.design[d].segments[0])].section;
    scanned.radius = r / wsum;
    scanned.width = w / wsum;
    scanned.height = h / wsum;
    out.section = dc.section;
    if (dc.section.shape == SectionShape::kRound) {
      const double rel = std::abs(scanned.radius - dc.section.radius) / std::max(dc.section.radius, 1e-6);
      if (rel > options_.size_snap_tolerance) {
        out.section = scanned;
        out.size_differs = true;
      }
    } else if (dc.section.shape == SectionShape::kRectangular && scanned.shape == SectionShape::kRectangular) {
      // Widths decide: the scan sees a duct's bottom across, but not its top
      // (its height comes from the sides' visible part), so a height alone
      // never rewrites the design's section.
      const double across = std::min(std::abs(scanned.width - dc.section.width) / std::max(dc.section.width, 1e-6),
                                     std::abs(scanned.width - dc.section.height) / std::max(dc.section.height, 1e-6));
      if (across > options_.size_snap_tolerance) {
        out.section = scanned;
        out.size_differs = true;
      } else {
        KeepSeenBottom(scanned, dc.section, &out);
      }
    }
    return out;
  }

  CorrectionResult Collect() const {
    CorrectionResult out;
    out.design.resize(design_.components.size());
    for (size_t d = 0; d < design_.components.size(); ++d) {
      const ComponentMatch& cm = match_.design[d];
      if (IsSegment(design_.components[d].kind)) {
        if (state_[d].axis) out.design[d] = Segment(d);
        continue;
      }
      CorrectedComponent& c = out.design[d];
      c.present = cm.confidence > 0;
      c.confidence = cm.confidence;
      c.section = design_.components[d].section;
    }
    for (const PlacedCentre& p : centres_) {
      CorrectedComponent& c = out.design[static_cast<size_t>(p.fitting)];
      c.placed = true;
      c.start = c.end = p.centre;
      c.corrections = p.corrected ? 1 : 0;
    }
    out.extra.resize(scan_.segments.size());
    for (size_t s = 0; s < scan_.segments.size(); ++s) {
      if (match_.design_of_segment[s] >= 0) continue;
      const AsBuiltSegment& seg = scan_.segments[s];
      CorrectedComponent& c = out.extra[s];
      c.present = c.placed = true;
      c.start = seg.start;
      c.end = seg.end;
      c.section = seg.section;
      c.width_axis = seg.width_axis;
      c.confidence = seg.confidence;
    }
    return out;
  }

  struct PlacedCentre {
    int fitting;
    Eigen::Vector3d centre;
    bool corrected = true;
  };

  const DesignModel& design_;
  const AsBuiltModel& scan_;
  const MatchResult& match_;
  const CorrectionOptions& options_;
  std::vector<std::vector<int>> adjacency_;
  std::vector<SegmentState> state_;
  std::vector<PlacedCentre> centres_;
};

}  // namespace

Result<CorrectionResult> CorrectWithDesignPriors(const DesignModel& design, const AsBuiltModel& as_built,
                                                 const MatchResult& match, const CorrectionOptions& options) {
  if (match.design.size() != design.components.size() ||
      match.design_of_segment.size() != as_built.segments.size() ||
      match.designs_of_segment.size() != as_built.segments.size())
    return Error{ErrorCode::kInvalidArgument, "the match result is not for this design and scan"};
  if (!(options.size_snap_tolerance >= 0 && options.size_snap_tolerance < 1))
    return Error{ErrorCode::kInvalidArgument, "size_snap_tolerance must be in [0, 1)"};
  return Corrector(design, as_built, match, options).Run();
}

}  // namespace asbuilt::bim
