// What COLMAP 3.8's command-line tools print, turned into progress: each
// stage's counter lines ("Processed file [3/14]", "Matching block [1/2,
// 2/2]", "Matching image [5/40]", "Registering image #7 (5)") give the
// fraction of the stage done. Also picks out the lines that explain a
// failure, for error messages.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace asbuilt::reconstruction {

enum class ColmapStage { kExtraction, kMatching, kMapping, kAlignment, kUndistortion, kDense, kFusion };

// "feature extraction", "matching", ...
std::string_view ColmapStageName(ColmapStage stage);

// The fraction of the stage a line reports, in [0, 1]; nullopt for a line
// that says nothing about progress. `images` is the number of images in
// the set (the mapper counts registered images only).
std::optional<double> ColmapProgressFromLine(ColmapStage stage, std::string_view line, size_t images);

// The lines of a COLMAP log that say what went wrong ("ERROR", "Check
// failed", "No good initial image pair", ...), joined with "; ", at most
// `max_chars`; else the last non-empty line.
std::string ColmapFailureReason(std::string_view log, size_t max_chars = 400);

}  // namespace asbuilt::reconstruction
