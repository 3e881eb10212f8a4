#include "core/common/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace asbuilt {

int ResolveThreadCount(int threads) {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

bool ParallelFor(size_t n, size_t chunk, int threads,
                 const std::function<void(size_t, size_t, int)>& body, const Progress& progress,
                 std::string_view stage) {
  if (n == 0) return !progress.cancelled();
  chunk = std::max<size_t>(chunk, 1);
  const size_t chunks = (n + chunk - 1) / chunk;
  const int workers = static_cast<int>(std::min<size_t>(ResolveThreadCount(threads), chunks));
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  std::atomic<bool> stop{false};
  const std::string stage_name(stage);

  auto work = [&](int thread) {
    for (;;) {
      if (stop.load(std::memory_order_relaxed)) return;
      const size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunks) return;
      const size_t begin = c * chunk;
      body(begin, std::min(n, begin + chunk), thread);
      const size_t finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (!progress.Update(stage_name, static_cast<double>(finished) / chunks)) {
        stop.store(true, std::memory_order_relaxed);
      }
    }
  };

  if (workers <= 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (int t = 1; t < workers; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  return !stop.load() && !progress.cancelled();
}

}  // namespace asbuilt
