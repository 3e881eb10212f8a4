#include "server/views/view_cache.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "core/io/cloud_io.h"

namespace asbuilt::views {
namespace {

Result<PointCloud> ReadCloud(const std::filesystem::path& path, const std::string& what, const Progress& progress) {
  io::ReadOptions options;
  options.non_finite = io::NonFinitePolicy::kDrop;  // a viewer shows what can be shown
  options.progress = progress;
  auto read = io::ReadPointCloud(path.string(), options);
  if (!read.ok()) return MakeError(read.error().code, what + ": " + read.error().message);
  return std::move(read->cloud);
}

}  // namespace

ReadAt BlobReadAt(const storage::BlobReader& blob) {
  return [&blob](uint64_t offset, void* buffer, size_t n) { return blob.ReadAt(offset, buffer, n); };
}

Result<std::shared_ptr<const CachedView>> ViewCache::Load(const std::string& key) {
  {
    std::lock_guard<std::mutex> lock(loaded_mutex_);
    if (auto it = loaded_.find(key); it != loaded_.end() && blobs_.Exists(it->second->sha256)) return it->second;
  }
  auto entry = store_.GetDerivedBlob(key);
  if (!entry.ok()) return entry.error();
  if (!entry->has_value()) return MakeError(ErrorCode::kNotFound, "no cached view " + key);
  auto blob = blobs_.Open((*entry)->sha256);
  if (!blob.ok()) return blob.error();
  auto header = ReadViewLodHeader(BlobReadAt(*blob), blob->size(), "cached view " + key);
  if (!header.ok()) return header.error();
  auto view = std::make_shared<const CachedView>(CachedView{(*entry)->sha256, std::move(*header)});
  std::lock_guard<std::mutex> lock(loaded_mutex_);
  loaded_[key] = view;
  return view;
}

Result<std::shared_ptr<const CachedView>> ViewCache::Build(const storage::DatasetFile& file, const std::string& what,
                                                           const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  builds_.fetch_add(1);
  auto path = blobs_.Path(file.sha256);
  if (!path.ok()) return MakeError(path.error().code, what + ": " + path.error().message);
  auto cloud = ReadCloud(*path, what, progress.Sub(0.0, 0.6));
  if (!cloud.ok()) return cloud.error();
  const auto read = std::chrono::steady_clock::now();
  auto lod = BuildViewLod(*cloud, options_.lod, progress.Sub(0.6, 0.9));
  if (!lod.ok()) return MakeError(lod.error().code, what + ": " + lod.error().message);
  const auto structured = std::chrono::steady_clock::now();
  auto writer = blobs_.NewWriter();
  if (!writer.ok()) return writer.error();
  storage::BlobWriter& out = **writer;
  if (auto st = WriteViewLodFile(*cloud, *lod, [&out](const void* data, size_t n) { return out.Write(data, n); });
      !st.ok()) {
    return st.error();
  }
  auto blob = out.Commit();
  if (!blob.ok()) return blob.error();
  storage::DerivedBlobRecord record;
  record.key = Key(file.sha256);
  record.sha256 = blob->sha256;
  record.size = blob->size;
  if (auto st = store_.PutDerivedBlob(record); !st.ok()) return st.error();
  (void)store_.PruneDerivedBlobs(options_.cache_budget_bytes);
  const auto seconds = [](auto from, auto to) { return std::chrono::duration<double>(to - from).count(); };
  const auto now = std::chrono::steady_clock::now();
  spdlog::info("{}: view built ({} points, {} tiles, {} levels) in {:.2f} s (read {:.2f} s, structure {:.2f} s, write {:.2f} s)",
               what, lod->order.size(), lod->tiles.size(), lod->level_count, seconds(start, now), seconds(start, read),
               seconds(read, structured), seconds(structured, now));
  return Load(record.key);
}

Result<std::shared_ptr<const CachedView>> ViewCache::Get(const storage::DatasetFile& file, const std::string& what,
                                                         bool* built_now, const Progress& progress) {
  *built_now = false;
  const std::string key = Key(file.sha256);
  if (auto view = Load(key); view.ok()) return view;
  else if (view.error().code != ErrorCode::kNotFound) spdlog::warn("{}: cached view unusable, building again: {}", what, view.error().message);
  std::lock_guard<std::mutex> build(build_mutex_);
  // Another request may have built it while this one waited.
  if (auto view = Load(key); view.ok()) return view;
  *built_now = true;
  return Build(file, what, progress);
}

}  // namespace asbuilt::views
