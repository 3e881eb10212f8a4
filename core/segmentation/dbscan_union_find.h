// A union-find over cell indices that several threads update at once
// without locks: roots are linked from the larger index to the smaller with
// a compare-and-swap, so no cycle can form and the final sets (connected
// components) are the same in any interleaving. Finding halves paths.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>

namespace asbuilt {

class ConcurrentUnionFind {
 public:
  explicit ConcurrentUnionFind(size_t n) : parent_(std::make_unique<std::atomic<uint32_t>[]>(n)), size_(n) {
    for (size_t i = 0; i < n; ++i) parent_[i].store(static_cast<uint32_t>(i), std::memory_order_relaxed);
  }
  size_t size() const { return size_; }

  uint32_t Find(uint32_t x) const {
    for (;;) {
      uint32_t p = parent_[x].load(std::memory_order_relaxed);
      if (p == x) return x;
      const uint32_t grand = parent_[p].load(std::memory_order_relaxed);
      if (grand != p) parent_[x].compare_exchange_weak(p, grand, std::memory_order_relaxed);
      x = grand;
    }
  }
  bool Same(uint32_t a, uint32_t b) const { return Find(a) == Find(b); }
  void Union(uint32_t a, uint32_t b) {
    for (;;) {
      a = Find(a);
      b = Find(b);
      if (a == b) return;
      if (a < b) std::swap(a, b);
      uint32_t expected = a;
      if (parent_[a].compare_exchange_strong(expected, b, std::memory_order_acq_rel)) return;
    }
  }

 private:
  std::unique_ptr<std::atomic<uint32_t>[]> parent_;
  size_t size_;
};

}  // namespace asbuilt
