#include "core/segmentation/uninitialized_allocator.h"

#include <cstdlib>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace asbuilt::uninitialized_allocator_detail {

namespace {
constexpr size_t kHugePage = size_t{2} << 20;
constexpr size_t kLarge = size_t{4} << 20;
}  // namespace

bool IsLarge(size_t bytes) { return bytes >= kLarge; }

void* AllocateLarge(size_t bytes) {
  if (!IsLarge(bytes)) return nullptr;
  const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure costs speed, nothing else
#endif
  return p;
}

void DeallocateLarge(void* p) { std::free(p); }

}  // namespace asbuilt::uninitialized_allocator_detail
