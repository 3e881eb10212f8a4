#include "core/segmentation/seed_order.h"

#include <array>
#include <cmath>
#include <cstring>

namespace asbuilt {

namespace {

// Maps a float to an unsigned key with the same order (negatives flipped, the
// sign bit of positives set), so an integer radix sort sorts the floats.
uint32_t OrderedBits(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
}

}  // namespace

std::vector<uint32_t> SeedOrder(std::span<const float> curvature, std::span<const uint8_t> usable) {
  std::vector<uint32_t> keys, order;
  keys.reserve(curvature.size());
  order.reserve(curvature.size());
  for (size_t i = 0; i < curvature.size(); ++i) {
    if (!std::isfinite(curvature[i]) || (!usable.empty() && !usable[i])) continue;
    keys.push_back(OrderedBits(curvature[i]));
    order.push_back(static_cast<uint32_t>(i));
  }
  // Three stable passes of 11 bits; indices start ascending, so equal keys
  // stay in index order.
  constexpr int kBits = 11;
  constexpr uint32_t kMask = (1u << kBits) - 1;
  std::vector<uint32_t> keys_tmp(keys.size()), order_tmp(order.size());
  for (int shift = 0; shift < 32; shift += kBits) {
    std::array<size_t, (1u << kBits) + 1> start{};
    for (const uint32_t key : keys) ++start[((key >> shift) & kMask) + 1];
    for (size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (size_t i = 0; i < keys.size(); ++i) {
      const size_t at = start[(keys[i] >> shift) & kMask]++;
      keys_tmp[at] = keys[i];
      order_tmp[at] = order[i];
    }
    keys.swap(keys_tmp);
    order.swap(order_tmp);
  }
  return order;
}

}  // namespace asbuilt
