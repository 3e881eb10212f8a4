#include "core/bim_update/component_verdicts.h"

#include <algorithm>
#include <string>

#include "core/bim/ifc_guid.h"

namespace asbuilt::bim {
namespace {

ComponentVerdict DesignVerdict(const DesignComponent& d, int index, const MatchResult& match,
                               const CorrectedComponent& c, const VerdictOptions& options) {
  ComponentVerdict v;
  v.design_index = index;
  ComponentUpdate& u = v.update;
  u.design_step_id = d.step_id;
  u.guid = d.guid;
  u.kind = d.kind;
  u.fitting = d.fitting;
  u.section = d.section;
  u.start = d.start;
  u.end = d.end;
  const ComponentMatch& m = match.design[static_cast<size_t>(index)];
  v.scanned_pieces = static_cast<int>(m.segments.size());
  v.inferred = m.inferred;
  if (!c.present) {
    u.status = UpdateStatus::kMissing;
    return v;
  }
  u.confidence = c.confidence;
  v.placed = c.placed;
  v.corrections = c.corrections;
  v.size_differs = c.size_differs;
  if (!c.placed) {
    // Present (its neighbours are) but nothing places it: the design stands.
    u.status = UpdateStatus::kConfirmed;
    return v;
  }
  u.deviation = std::max((c.start - d.start).norm(), (c.end - d.end).norm());
  const bool corrected = u.deviation > options.confirm_tolerance || c.size_differs;
  u.status = corrected ? UpdateStatus::kCorrected : UpdateStatus::kConfirmed;
  if (corrected) {
    u.start = c.start;
    u.end = c.end;
    u.section = c.section;
    u.width_axis = c.width_axis;
  }
  return v;
}

ComponentVerdict ExtraVerdict(const AsBuiltSegment& s, int scanned, const CorrectedComponent& c,
                              const VerdictOptions& options) {
  ComponentVerdict v;
  ComponentUpdate& u = v.update;
  u.status = UpdateStatus::kExtra;
  u.kind = s.kind;
  u.start = c.start;
  u.end = c.end;
  u.section = c.section;
  u.width_axis = c.width_axis;
  u.confidence = c.confidence;
  std::string key = options.guid_key;
  key += "/extra/";
  key += std::to_string(scanned);
  u.guid = DeterministicIfcGuid(key);
  v.scanned_pieces = 1;
  v.placed = true;
  return v;
}

}  // namespace

std::vector<ComponentVerdict> JudgeComponents(const DesignModel& design, const AsBuiltModel& as_built,
                                              const MatchResult& match, const CorrectionResult& corrected,
                                              const VerdictOptions& options) {
  std::vector<ComponentVerdict> out;
  out.reserve(design.components.size());
  for (size_t d = 0; d < design.components.size(); ++d)
    out.push_back(DesignVerdict(design.components[d], static_cast<int>(d), match, corrected.design[d], options));
  for (size_t s = 0; s < as_built.segments.size(); ++s)
    if (match.design_of_segment[s] < 0 && corrected.extra[s].present)
      out.push_back(ExtraVerdict(as_built.segments[s], static_cast<int>(s), corrected.extra[s], options));
  return out;
}

VerdictSummary Summarise(const std::vector<ComponentVerdict>& verdicts) {
  VerdictSummary s;
  int placed = 0;
  double sum = 0.0;
  for (const ComponentVerdict& v : verdicts) {
    switch (v.update.status) {
      case UpdateStatus::kConfirmed: ++s.confirmed; break;
      case UpdateStatus::kCorrected: ++s.corrected; break;
      case UpdateStatus::kMissing: ++s.missing; break;
      case UpdateStatus::kExtra: ++s.extra; break;
    }
    if (v.design_index >= 0 && v.placed) {
      ++placed;
      sum += v.update.deviation;
      s.max_deviation = std::max(s.max_deviation, v.update.deviation);
    }
  }
  s.mean_deviation = placed > 0 ? sum / placed : 0.0;
  return s;
}

}  // namespace asbuilt::bim
