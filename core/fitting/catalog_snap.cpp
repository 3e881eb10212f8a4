#include "core/fitting/catalog_snap.h"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace asbuilt {

namespace {

struct Candidate {
  const catalog::PipeSize* size = nullptr;
  bool site = false;
  double abs_difference = 0.0;
};

Status ValidateOptions(double radius, const SnapOptions& o) {
  if (!std::isfinite(radius) || radius <= 0.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "fitted_radius_m: must be finite and positive, got " + std::to_string(radius));
  }
  if (!std::isfinite(o.tolerance_m) || o.tolerance_m <= 0.0 || o.tolerance_m > 1.0) {
    return MakeError(ErrorCode::kInvalidArgument, "snap_tolerance: must be in (0, 1] m");
  }
  if (!std::isfinite(o.ambiguity_margin_m) || o.ambiguity_margin_m < 0.0 ||
      o.ambiguity_margin_m > o.tolerance_m) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "ambiguity_margin_m: must be in [0, snap_tolerance]");
  }
  if (o.site_catalog_only && o.site_catalog == nullptr) {
    return MakeError(ErrorCode::kInvalidArgument, "site_catalog_only: no site catalog given");
  }
  for (const auto& s : o.standards) {
    if (s.empty()) return MakeError(ErrorCode::kInvalidArgument, "standards: empty standard name");
  }
  return Status::Ok();
}

// Position of a standard in the caller's list (or the built-in order).
int StandardRank(std::string_view standard, const std::vector<std::string>& preferred) {
  if (!preferred.empty()) {
    const auto it = std::find(preferred.begin(), preferred.end(), standard);
    return static_cast<int>(it - preferred.begin());
  }
  if (standard == catalog::kAsmeB3610) return 0;
  if (standard == catalog::kEn10220) return 1;
  return 2;
}

bool Allowed(const catalog::PipeSize& size, const std::vector<std::string>& standards) {
  return standards.empty() ||
         std::find(standards.begin(), standards.end(), size.standard) != standards.end();
}

// Preference between two candidates of (about) the same difference.
bool Prefer(const Candidate& a, const Candidate& b, const std::vector<std::string>& preferred) {
  if (a.site != b.site) return a.site;
  const int ra = StandardRank(a.size->standard, preferred);
  const int rb = StandardRank(b.size->standard, preferred);
  if (ra != rb) return ra < rb;
  if (a.size->standard != b.size->standard) return a.size->standard < b.size->standard;
  if (a.size->outside_diameter_m != b.size->outside_diameter_m) {
    return a.size->outside_diameter_m < b.size->outside_diameter_m;
  }
  return a.size->nominal < b.size->nominal;
}

void Collect(const catalog::PipeCatalog& catalog, bool site, double od, const SnapOptions& o,
             std::vector<Candidate>& out, bool& any_allowed) {
  for (const auto& size : catalog.sizes()) {
    if (!Allowed(size, o.standards)) continue;
    any_allowed = true;
    const double diff = std::abs(od - size.outside_diameter_m);
    if (diff <= o.tolerance_m) out.push_back({&size, site, diff});
  }
}

}  // namespace

Result<SnapResult> SnapToCatalog(double fitted_radius_m, const SnapOptions& options) {
  if (Status s = ValidateOptions(fitted_radius_m, options); !s) return s.error();
  const double od = 2.0 * fitted_radius_m;

  std::vector<Candidate> candidates;
  bool any_allowed = false;
  if (options.site_catalog != nullptr) {
    Collect(*options.site_catalog, true, od, options, candidates, any_allowed);
  }
  if (!options.site_catalog_only) {
    const auto& def = options.default_catalog ? *options.default_catalog : catalog::DefaultPipeCatalog();
    Collect(def, false, od, options, candidates, any_allowed);
  }
  if (!any_allowed) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "standards: no catalog holds a size of the requested standards");
  }

  SnapResult result;
  result.fitted_radius_m = fitted_radius_m;
  result.fitted_outside_diameter_m = od;
  if (candidates.empty()) return result;

  double best = candidates.front().abs_difference;
  for (const auto& c : candidates) best = std::min(best, c.abs_difference);
  // Everything about as good as the best competes on preference alone.
  std::vector<Candidate> tied;
  for (const auto& c : candidates) {
    if (c.abs_difference <= best + options.ambiguity_margin_m) tied.push_back(c);
  }
  std::sort(tied.begin(), tied.end(),
            [&](const Candidate& a, const Candidate& b) { return Prefer(a, b, options.standards); });

  result.size = *tied.front().size;
  result.from_site_catalog = tied.front().site;
  result.difference_m = od - tied.front().size->outside_diameter_m;
  for (size_t i = 1; i < tied.size(); ++i) result.alternatives.push_back(*tied[i].size);
  return result;
}

}  // namespace asbuilt
