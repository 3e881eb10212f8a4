// Views of dataset files, kept in the store's derived-data cache under
// "view:v2:<file sha256>" (v2: isolated points wait for level 2): the first
// request for a file reads the cloud, builds its ViewLod and stores the view
// file as a blob; later requests (and later server runs) read the header
// once and then only the tiles asked for.
// One build runs at a time (a 20M-point cloud takes ~1 GiB while it builds);
// a second request for the same file waits for the first and reuses it.
// A build interrupted (a crash, a cancel) leaves nothing: the view file is a
// blob written to the store's tmp/ and renamed into place when complete
// (BlobWriter::Commit), and the cache record is written only after that.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"
#include "server/views/view_lod.h"
#include "server/views/view_lod_file.h"

namespace asbuilt::views {

struct ViewCacheOptions {
  ViewLodOptions lod;
  uint64_t cache_budget_bytes = uint64_t{32} << 30;  // the derived-data cache, least recently used go first
};

// Positional reads of a blob, as the view file readers take them.
ReadAt BlobReadAt(const storage::BlobReader& blob);

struct CachedView {
  std::string sha256;  // of the view file's blob
  ViewLodHeader header;
};

class ViewCache {
 public:
  ViewCache(storage::MetadataStore& store, storage::BlobStore& blobs, ViewCacheOptions options = {})
      : store_(store), blobs_(blobs), options_(options) {}

  // The view of one dataset file; `built_now` tells whether this call built
  // it. `what` names the dataset in errors. Read errors are the cloud
  // reader's (file, byte offset); kDegenerate for a cloud without a finite point;
  // kCancelled when `progress` asks to stop (nothing is cached then).
  Result<std::shared_ptr<const CachedView>> Get(const storage::DatasetFile& file, const std::string& what,
                                                bool* built_now, const Progress& progress = {});
  // Whether the view of `file` is cached already (no build, no wait).
  bool Cached(const storage::DatasetFile& file) { return Load(Key(file.sha256)).ok(); }
  // Builds started since construction (each one read a cloud).
  int builds() const { return builds_.load(); }

  // The view file of a view Get returned, for ReadViewTilePart.
  Result<storage::BlobReader> Open(const CachedView& view) const { return blobs_.Open(view.sha256); }

  static std::string Key(const std::string& file_sha256) { return "view:v2:" + file_sha256; }

 private:
  Result<std::shared_ptr<const CachedView>> Load(const std::string& key);
  Result<std::shared_ptr<const CachedView>> Build(const storage::DatasetFile& file, const std::string& what,
                                                  const Progress& progress);

  storage::MetadataStore& store_;
  storage::BlobStore& blobs_;
  ViewCacheOptions options_;
  std::mutex build_mutex_;  // held while a view is built: one at a time
  std::atomic<int> builds_{0};
  std::mutex loaded_mutex_;
  std::map<std::string, std::shared_ptr<const CachedView>> loaded_;  // by key; headers only (small)
};

}  // namespace asbuilt::views
