#include "core/bim_update/truth_evaluation.h"

#include <algorithm>
#include <map>

namespace asbuilt::bim {
namespace {

bool IsSegment(DesignKind k) { return k == DesignKind::kPipeSegment || k == DesignKind::kDuctSegment; }

bool Installed(const synth::MepTruthComponent& t) {
  return t.status != synth::MepTruthStatus::kMissing && t.status != synth::MepTruthStatus::kExtra;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void EvaluateSegments(const std::map<std::string, const ComponentVerdict*>& by_guid,
                      const synth::MepCeilingScene& scene, TruthEvaluation* e) {
  std::vector<double> errors[3];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double fitting_sum = 0.0;
  for (const synth::MepTruthComponent& t : scene.truth) {
    if (!Installed(t)) continue;
    auto it = by_guid.find(t.guid);
    const ComponentVerdict* v = it == by_guid.end() ? nullptr : it->second;
    const bool placed = v != nullptr && v->update.status != UpdateStatus::kMissing && v->placed;
    if (!IsSegment(t.kind)) {
      ++e->installed_fittings;
      if (placed) {
        ++e->placed_fittings;
        fitting_sum += (v->update.start - t.as_built_start).norm();
      }
      continue;
    }
    ++e->installed_segments;
    if (!placed) {
      e->unmatched.push_back(t.guid);
      continue;
    }
    ++e->matched_segments;
    const ComponentUpdate& u = v->update;
    const bool same = (u.start - t.as_built_start).norm() <= (u.start - t.as_built_end).norm();
    const Eigen::Vector3d e0 = ((same ? u.start : u.end) - t.as_built_start).cwiseAbs();
    const Eigen::Vector3d e1 = ((same ? u.end : u.start) - t.as_built_end).cwiseAbs();
    if (std::max(e0.maxCoeff(), e1.maxCoeff()) > 0.05) {
      ++e->wrong_segments;
      e->wrong.push_back(t.guid);
    }
    sum += e0 + e1;
    for (int k = 0; k < 3; ++k) {
      errors[k].push_back(e0[k]);
      errors[k].push_back(e1[k]);
    }
  }
  const double ends = 2.0 * std::max(e->matched_segments, 1);
  e->mean_end_error = sum / ends;
  for (int k = 0; k < 3; ++k) e->median_end_error[k] = Median(errors[k]);
  e->fitting_mean_error_m = fitting_sum / std::max(e->placed_fittings, 1);
}

void EvaluateMissingAndExtra(const BimUpdateResult& result, const std::map<std::string, const ComponentVerdict*>& by_guid,
                             const synth::MepCeilingScene& scene, TruthEvaluation* e) {
  for (const synth::MepTruthComponent& t : scene.truth) {
    if (!IsSegment(t.kind)) continue;
    if (t.status == synth::MepTruthStatus::kMissing) {
      ++e->missing_truth;
      auto it = by_guid.find(t.guid);
      e->missing_reported += it != by_guid.end() && it->second->update.status == UpdateStatus::kMissing;
    } else if (t.status == synth::MepTruthStatus::kExtra) {
      ++e->extra_truth;
      const Eigen::Vector3d truth_mid = 0.5 * (t.as_built_start + t.as_built_end);
      bool found = false;
      for (const ComponentVerdict& v : result.verdicts)
        found = found || (v.update.status == UpdateStatus::kExtra &&
                          (0.5 * (v.update.start + v.update.end) - truth_mid).norm() < 0.3);
      e->extra_found += found;
    }
  }
  e->missing_reported_wrongly = static_cast<int>(e->unmatched.size());
}

}  // namespace

TruthEvaluation EvaluateAgainstTruth(const BimUpdateResult& result, const synth::MepCeilingScene& scene) {
  TruthEvaluation e;
  const Eigen::Isometry3d found(result.registration.scan_to_design);
  for (const Eigen::Vector3d& s : scene.stations)
    e.registration_error_m =
        std::max(e.registration_error_m, (found * (scene.scan_to_design.inverse() * s) - s).norm());
  std::map<std::string, const ComponentVerdict*> by_guid;
  for (const ComponentVerdict& v : result.verdicts)
    if (v.design_index >= 0) by_guid[v.update.guid] = &v;
  EvaluateSegments(by_guid, scene, &e);
  EvaluateMissingAndExtra(result, by_guid, scene, &e);
  std::vector<ScanClass> truth(result.scan.size(), ScanClass::kOther);
  for (size_t i = 0; i < truth.size() && i < result.scan.labels().size(); ++i)
    truth[i] = static_cast<ScanClass>(result.scan.labels()[i]);
  auto classes = bim_scan::ScoreClasses(result.as_built.point_class, truth);
  if (classes.ok()) e.classes = std::move(*classes);
  return e;
}

}  // namespace asbuilt::bim
