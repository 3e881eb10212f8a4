#include "server/views/view_prebuilder.h"

#include <spdlog/spdlog.h>

namespace asbuilt::views {

ViewPrebuilder::ViewPrebuilder(ViewCache& cache) : cache_(cache), worker_([this] { WorkerLoop(); }) {}

ViewPrebuilder::~ViewPrebuilder() { Stop(); }

void ViewPrebuilder::Enqueue(const storage::DatasetRecord& dataset) {
  if (dataset.kind != storage::DatasetKind::kPointCloud || dataset.files.size() != 1) return;
  const storage::DatasetFile& file = dataset.files.front();
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_ || !pending_.insert(file.sha256).second) return;
  queue_.push_back(Item{file, "dataset " + dataset.id + " (" + dataset.name + ")"});
  wake_.notify_one();
}

void ViewPrebuilder::WaitIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return stopping_ || (queue_.empty() && !busy_); });
}

void ViewPrebuilder::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
    wake_.notify_all();
    idle_.notify_all();
  }
  if (worker_.joinable()) worker_.join();
}

int64_t ViewPrebuilder::built() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return built_;
}

int64_t ViewPrebuilder::failed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failed_;
}

void ViewPrebuilder::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    Item item = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    Prepare(item);
    lock.lock();
    busy_ = false;
    pending_.erase(item.file.sha256);
    if (queue_.empty()) idle_.notify_all();
  }
}

void ViewPrebuilder::Prepare(const Item& item) {
  // Cancelled (at the build's next progress check) when the server stops.
  const Progress progress([this](std::string_view, double) {
    std::lock_guard<std::mutex> lock(mutex_);
    return !stopping_;
  });
  bool built_now = false;
  auto view = cache_.Get(item.file, item.what, &built_now, progress);
  std::lock_guard<std::mutex> lock(mutex_);
  if (view.ok()) {
    if (built_now) ++built_;
    return;
  }
  if (view.error().code == ErrorCode::kCancelled && stopping_) return;
  ++failed_;
  spdlog::warn("{}: view not prepared: {}", item.what, view.error().message);
}

}  // namespace asbuilt::views
