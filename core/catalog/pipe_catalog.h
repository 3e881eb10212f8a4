// Pipe sizes: which outside diameters exist, by standard and nominal size.
//
// A PipeCatalog is plain data: a list of sizes, each naming its standard
// ("ASME B36.10M", "EN 10220"), its nominal designation ("NPS 6", "DN150")
// and its outside diameter in metres. Fitting snaps a measured diameter to
// the nearest catalog size; a site may bring its own catalog (Create), the
// default one (DefaultPipeCatalog) holds ASME B36.10M/B36.19M NPS 1/8 to 48
// and EN 10220 series 1 DN6 to DN1200.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::catalog {

inline constexpr std::string_view kAsmeB3610 = "ASME B36.10M";
inline constexpr std::string_view kEn10220 = "EN 10220";

struct PipeSize {
  std::string standard;       // "ASME B36.10M", "EN 10220", or a site's own name
  std::string nominal;        // "NPS 1 1/4", "DN150"
  double outside_diameter_m = 0.0;
  // The nominal size as a length: NPS inches x 25.4 mm, or the DN number in
  // mm. Long-radius elbows have a centre-line radius of 1.5 x this.
  double nominal_size_m = 0.0;
};

class PipeCatalog {
 public:
  PipeCatalog() = default;  // empty

  // Validates (non-empty names, finite positive sizes, no duplicate
  // standard + nominal) and sorts by outside diameter, then standard.
  static Result<PipeCatalog> Create(std::vector<PipeSize> sizes);

  // All sizes, ascending outside diameter (ties: by standard name).
  std::span<const PipeSize> sizes() const { return sizes_; }
  size_t size() const { return sizes_.size(); }
  bool empty() const { return sizes_.empty(); }

  // Lookup by nominal designation, ignoring case, spaces and '-'
  // ("nps 1-1/4" finds "NPS 1 1/4", "dn 150" finds "DN150"). With an empty
  // `standard` any standard matches (NPS and DN names never collide).
  // nullptr when absent.
  const PipeSize* FindNominal(std::string_view nominal, std::string_view standard = {}) const;

  // The size whose outside diameter is nearest to `outside_diameter_m`,
  // optionally within one standard; nullptr when none qualifies or the
  // diameter is not finite.
  const PipeSize* NearestByOutsideDiameter(double outside_diameter_m,
                                           std::string_view standard = {}) const;

  // Sizes of one standard, ascending outside diameter.
  std::vector<PipeSize> OfStandard(std::string_view standard) const;

 private:
  std::vector<PipeSize> sizes_;
};

// ASME B36.10M (= B36.19M outside diameters) NPS 1/8 .. 48 and EN 10220
// series 1 DN6 .. DN1200.
const PipeCatalog& DefaultPipeCatalog();

// "NPS 1-1/4" -> "NPS11/4": the key FindNominal compares.
std::string NormalizeNominal(std::string_view nominal);

}  // namespace asbuilt::catalog
