// A small parallel loop over [0, n) in dynamically scheduled chunks, with
// cooperative cancellation through Progress. Used where OpenMP would do, so
// that the core does not depend on an OpenMP runtime.
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>

#include "core/common/progress.h"

namespace asbuilt {

// threads <= 0 means std::thread::hardware_concurrency().
int ResolveThreadCount(int threads);

// Calls body(begin, end, thread_index) on disjoint chunks covering [0, n).
// Returns false when progress reported cancellation (remaining chunks are
// skipped). Progress of `stage` is reported as the fraction of chunks done.
bool ParallelFor(size_t n, size_t chunk, int threads,
                 const std::function<void(size_t begin, size_t end, int thread)>& body,
                 const Progress& progress = {}, std::string_view stage = {});

}  // namespace asbuilt
