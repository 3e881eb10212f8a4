// An allocator for large buffers that are written in full right after they
// are sized (the 1 GB neighbour lists of 5M points): vector::resize leaves
// trivial elements uninitialised instead of zeroing them on one thread, and
// buffers of 4 MiB and more are asked for transparent huge pages (Linux),
// which cuts first-touch page faults 512-fold.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace asbuilt {

namespace uninitialized_allocator_detail {
void* AllocateLarge(size_t bytes);  // nullptr when not large
bool IsLarge(size_t bytes);
void DeallocateLarge(void* p);
}  // namespace uninitialized_allocator_detail

template <class T>
class UninitializedAllocator {
 public:
  using value_type = T;
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}

  T* allocate(size_t n) {
    if (void* p = uninitialized_allocator_detail::AllocateLarge(n * sizeof(T))) return static_cast<T*>(p);
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, size_t n) noexcept {
    if (uninitialized_allocator_detail::IsLarge(n * sizeof(T))) {
      uninitialized_allocator_detail::DeallocateLarge(p);
    } else {
      std::allocator<T>().deallocate(p, n);
    }
  }
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;  // default-, not value-initialised
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const UninitializedAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace asbuilt
