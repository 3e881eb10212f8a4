#include "core/reconstruction/colmap_log.h"

#include <algorithm>
#include <charconv>
#include <vector>

namespace asbuilt::reconstruction {
namespace {

// Reads "[a/b" after `key`: a and b.
bool ReadCounter(std::string_view line, std::string_view key, size_t& a, size_t& b, size_t* end = nullptr) {
  const size_t at = line.find(key);
  if (at == std::string_view::npos) return false;
  size_t i = at + key.size();
  if (i >= line.size() || line[i] != '[') return false;
  ++i;
  auto r1 = std::from_chars(line.data() + i, line.data() + line.size(), a);
  if (r1.ec != std::errc() || r1.ptr == line.data() + line.size() || *r1.ptr != '/') return false;
  auto r2 = std::from_chars(r1.ptr + 1, line.data() + line.size(), b);
  if (r2.ec != std::errc() || b == 0) return false;
  if (end) *end = static_cast<size_t>(r2.ptr - line.data());
  return true;
}

std::optional<double> Fraction(size_t a, size_t b) {
  if (b == 0) return std::nullopt;
  return std::clamp(static_cast<double>(a) / static_cast<double>(b), 0.0, 1.0);
}

std::optional<double> MatchingProgress(std::string_view line) {
  size_t a = 0, b = 0, end = 0;
  // Exhaustive: "Matching block [i/n, j/m]": blocks of rows and columns.
  if (ReadCounter(line, "Matching block ", a, b, &end)) {
    std::string_view rest = line.substr(end);
    size_t c = 0, d = 0;
    if (rest.starts_with(", ")) {
      const std::string_view inner = rest.substr(2);
      auto r1 = std::from_chars(inner.data(), inner.data() + inner.size(), c);
      if (r1.ec == std::errc() && r1.ptr != inner.data() + inner.size() && *r1.ptr == '/') {
        auto r2 = std::from_chars(r1.ptr + 1, inner.data() + inner.size(), d);
        if (r2.ec == std::errc() && d > 0) return Fraction((a - 1) * d + c, b * d);
      }
    }
    return Fraction(a, b);
  }
  // Spatial and sequential: "Matching image [i/n]".
  if (ReadCounter(line, "Matching image ", a, b)) return Fraction(a, b);
  return std::nullopt;
}

std::optional<double> MappingProgress(std::string_view line, size_t images) {
  // "Registering image #12 (7)": the 7th image registered. The first pair
  // is "Initializing with image pair #1 and #2".
  if (line.find("Initializing with image pair") != std::string_view::npos) return Fraction(2, std::max<size_t>(images, 2));
  const size_t at = line.find("Registering image #");
  if (at == std::string_view::npos) return std::nullopt;
  const size_t open = line.find('(', at);
  if (open == std::string_view::npos) return std::nullopt;
  size_t k = 0;
  auto r = std::from_chars(line.data() + open + 1, line.data() + line.size(), k);
  if (r.ec != std::errc()) return std::nullopt;
  return Fraction(k, std::max<size_t>(images, 1));
}

}  // namespace

std::string_view ColmapStageName(ColmapStage stage) {
  switch (stage) {
    case ColmapStage::kExtraction: return "feature extraction";
    case ColmapStage::kMatching: return "matching";
    case ColmapStage::kMapping: return "mapping";
    case ColmapStage::kAlignment: return "alignment";
    case ColmapStage::kUndistortion: return "undistortion";
    case ColmapStage::kDense: return "dense stereo";
    case ColmapStage::kFusion: return "fusion";
  }
  return "colmap";
}

std::optional<double> ColmapProgressFromLine(ColmapStage stage, std::string_view line, size_t images) {
  size_t a = 0, b = 0;
  switch (stage) {
    case ColmapStage::kExtraction:
      if (ReadCounter(line, "Processed file ", a, b)) return Fraction(a, b);
      return std::nullopt;
    case ColmapStage::kMatching:
      return MatchingProgress(line);
    case ColmapStage::kMapping:
      return MappingProgress(line, images);
    case ColmapStage::kUndistortion:
      if (ReadCounter(line, "Undistorting image ", a, b)) return Fraction(a, b);
      return std::nullopt;
    case ColmapStage::kDense:
      if (ReadCounter(line, "Processing view ", a, b)) return Fraction(a, b);
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

std::string ColmapFailureReason(std::string_view log, size_t max_chars) {
  static constexpr std::string_view kMarkers[] = {"ERROR", "Error", "error:", "Check failed", "No good initial",
                                                  "requires CUDA", "Failed", "failed"};
  std::vector<std::string_view> picked;
  std::string_view last;
  size_t start = 0;
  while (start < log.size()) {
    size_t end = log.find_first_of("\r\n", start);
    if (end == std::string_view::npos) end = log.size();
    std::string_view line = log.substr(start, end - start);
    while (!line.empty() && (line.front() == ' ' || line.front() == '=' || line.front() == '>')) line.remove_prefix(1);
    if (!line.empty()) {
      last = line;
      for (std::string_view m : kMarkers) {
        if (line.find(m) != std::string_view::npos) {
          if (std::find(picked.begin(), picked.end(), line) == picked.end()) picked.push_back(line);
          break;
        }
      }
    }
    start = end + 1;
  }
  std::string out;
  if (picked.empty() && !last.empty()) picked.push_back(last);
  for (std::string_view line : picked) {
    if (!out.empty()) out += "; ";
    out += line;
    if (out.size() >= max_chars) {
      out.resize(max_chars);
      break;
    }
  }
  return out;
}

}  // namespace asbuilt::reconstruction
