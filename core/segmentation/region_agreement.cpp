#include "core/segmentation/region_agreement.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

namespace asbuilt {

namespace {

size_t CountLabels(std::span<const int32_t> labels) {
  int32_t top = -1;
  for (const int32_t l : labels) top = std::max(top, l);
  return static_cast<size_t>(top + 1);
}

}  // namespace

RegionAgreement CompareRegionLabels(std::span<const int32_t> a, std::span<const int32_t> b) {
  RegionAgreement out;
  if (a.size() != b.size()) {
    out.agreement = 0.0;
    return out;
  }
  out.regions_a = CountLabels(a);
  out.regions_b = CountLabels(b);
  std::vector<size_t> size_a(out.regions_a), size_b(out.regions_b);
  std::unordered_map<uint64_t, size_t> overlap;  // (la << 32 | lb) -> points
  size_t labelled = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] >= 0) ++size_a[static_cast<size_t>(a[i])];
    if (b[i] >= 0) ++size_b[static_cast<size_t>(b[i])];
    labelled += a[i] >= 0 || b[i] >= 0;
    if (a[i] >= 0 && b[i] >= 0) ++overlap[uint64_t{static_cast<uint32_t>(a[i])} << 32 | static_cast<uint32_t>(b[i])];
  }
  if (labelled == 0) return out;
  // Best partner of each region on either side (largest overlap, then lowest label).
  std::vector<std::pair<size_t, int64_t>> best_a(out.regions_a, {0, -1}), best_b(out.regions_b, {0, -1});
  for (const auto& [key, count] : overlap) {
    const auto la = static_cast<int64_t>(key >> 32), lb = static_cast<int64_t>(key & 0xffffffffu);
    auto better = [&](const std::pair<size_t, int64_t>& cur, int64_t label) {
      return count > cur.first || (count == cur.first && label < cur.second);
    };
    if (better(best_a[static_cast<size_t>(la)], lb)) best_a[static_cast<size_t>(la)] = {count, lb};
    if (better(best_b[static_cast<size_t>(lb)], la)) best_b[static_cast<size_t>(lb)] = {count, la};
  }
  size_t agreed = 0;
  for (size_t la = 0; la < out.regions_a; ++la) {
    const int64_t lb = best_a[la].second;
    if (lb < 0 || best_b[static_cast<size_t>(lb)].second != static_cast<int64_t>(la)) continue;
    ++out.matched_regions;
    agreed += best_a[la].first;
    out.identical_regions += best_a[la].first == size_a[la] && best_a[la].first == size_b[static_cast<size_t>(lb)];
  }
  out.agreement = static_cast<double>(agreed) / static_cast<double>(labelled);
  return out;
}

}  // namespace asbuilt
