// A site's own pipe catalog from a file: CSV or JSON, chosen by content
// (JSON when the first non-blank byte is '{' or '[').
//
// CSV: a header row naming the columns (any order, any case): standard,
// nominal, outside_diameter_mm, and optionally wall_thickness_mm, schedule,
// nominal_size_mm; other columns are ignored. Comma or semicolon separated
// (the header decides); with ';' a decimal comma is accepted ("168,3").
// Fields may be double-quoted. Lines starting with '#' and blank lines are
// skipped.
//
// JSON: an array of objects with the same keys, or {"sizes": [...]}.
//
// Rows with the same standard and nominal (one per schedule) must agree on
// the outside diameter and become one PipeSize; their wall thicknesses are
// kept in CatalogFile::walls (PipeSize has no wall thickness). The nominal
// size comes from nominal_size_mm, else from an "NPS ..." or "DN..." name,
// else 0 (unknown).
//
// Errors are kInvalidData naming the file, the line (CSV) or the element
// (JSON) and the field. Absurd values are refused: an outside diameter that
// is not a finite number in (0, 5000] mm, a wall thickness outside (0, OD/2).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/catalog/pipe_catalog.h"
#include "core/common/error.h"

namespace asbuilt::catalog {

inline constexpr double kMaxOutsideDiameterM = 5.0;
inline constexpr uint64_t kMaxCatalogFileBytes = uint64_t{64} << 20;

struct PipeWall {
  std::string standard;
  std::string nominal;
  std::string schedule;          // "" when the file gives none
  double wall_thickness_m = 0.0;
};

struct CatalogFile {
  PipeCatalog catalog;
  std::vector<PipeWall> walls;   // in file order
};

// kNotFound / kIoError when unreadable, kResourceExhausted above
// kMaxCatalogFileBytes.
Result<CatalogFile> ReadPipeCatalogFile(const std::filesystem::path& file);

// `name` is what errors call the source.
Result<CatalogFile> ParsePipeCatalogCsv(std::string_view text, std::string_view name);
Result<CatalogFile> ParsePipeCatalogJson(std::string_view text, std::string_view name);

// "NPS 1 1/4" / "NPS 1-1/4" -> 0.03175 m, "DN150" / "DN 150" -> 0.150 m;
// 0 for anything else.
double NominalSizeFromName(std::string_view nominal);

}  // namespace asbuilt::catalog
