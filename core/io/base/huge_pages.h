// Asks the kernel to back a large, freshly reserved buffer with transparent
// huge pages. Filling a 10M-point cloud otherwise takes ~75 000 4-KiB page
// faults, which cost more than decoding the file (measured: about half of
// the read time in a VM). Purely advisory: without THP nothing changes.
#pragma once

#include <cstddef>
#include <vector>

namespace asbuilt::io {

void AdviseHugePages(void* data, size_t bytes);

template <typename T, typename A>
void AdviseHugePages(std::vector<T, A>& v) {
  AdviseHugePages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace asbuilt::io
