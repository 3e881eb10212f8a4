// Snapping a fitted pipe radius to a catalog size (step 6 of issue 4).
//
// The fitted outside diameter (2 x radius) is compared with every candidate
// size: the default catalog (ASME B36.10M NPS 1/8..48 and EN 10220 DN6..1200)
// and/or a site's own catalog (the P&ID sizes), optionally limited to some
// standards. The nearest size within `tolerance_m` on the outside diameter
// wins; none within it leaves the pipe "unsnapped".
//
// Ambiguity (documented in docs/algorithms-fitting-pipes.md): sizes of
// different standards can share an outside diameter (NPS 6 and DN150 are
// both 168.3 mm) or differ by a fraction of a millimetre (NPS 1 33.4 mm,
// DN25 33.7 mm), below what a scan resolves. A site that uses one standard
// should say so (`standards` or a site catalog): only then can such sizes
// be told apart. Candidates whose |difference| is within
// `ambiguity_margin_m` of the best one are treated as equally good, and the
// choice between them is deterministic: a site-catalog size first (it names
// what is actually installed), then the earlier entry of `standards` (when
// given), then ASME B36.10M, then EN 10220, then any other standard by name,
// then the smaller outside diameter, then the nominal name. The others are
// listed in SnapResult::alternatives.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/catalog/pipe_catalog.h"
#include "core/common/error.h"

namespace asbuilt {

inline constexpr double kDefaultSnapToleranceM = 0.005;
// Half a millimetre on the diameter: the fit's own uncertainty (about
// 0.25 mm on the radius), and more than the gaps between NPS 3/4 and DN20
// (0.2 mm), NPS 1 and DN25 (0.3 mm), NPS 1 1/4 and DN32, NPS 10 and DN250.
inline constexpr double kDefaultSnapAmbiguityM = 0.0005;

struct SnapOptions {
  double tolerance_m = kDefaultSnapToleranceM;  // on the outside diameter, (0, 1]
  double ambiguity_margin_m = kDefaultSnapAmbiguityM;  // [0, tolerance_m]
  std::vector<std::string> standards;  // only these standards (and their order); empty = all
  // The default catalog; nullptr = catalog::DefaultPipeCatalog().
  const catalog::PipeCatalog* default_catalog = nullptr;
  const catalog::PipeCatalog* site_catalog = nullptr;  // optional
  bool site_catalog_only = false;  // needs site_catalog
};

struct SnapResult {
  double fitted_radius_m = 0.0;
  double fitted_outside_diameter_m = 0.0;
  std::optional<catalog::PipeSize> size;  // empty = unsnapped
  bool from_site_catalog = false;
  // fitted outside diameter minus the catalog one (0 when unsnapped).
  double difference_m = 0.0;
  // Other sizes within ambiguity_margin_m of the chosen one's difference,
  // in preference order (empty in the usual, unambiguous case).
  std::vector<catalog::PipeSize> alternatives;

  bool snapped() const { return size.has_value(); }
};

// kInvalidArgument naming the field for a radius that is not finite and
// positive, a tolerance outside (0, 1] m, a margin outside [0, tolerance],
// site_catalog_only without a site catalog, an empty standard name, or
// standards none of the catalogs holds.
Result<SnapResult> SnapToCatalog(double fitted_radius_m, const SnapOptions& options = {});

}  // namespace asbuilt
