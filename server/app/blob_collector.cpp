#include "server/app/blob_collector.h"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <algorithm>
#include <ctime>
#include <string>
#include <vector>

namespace asbuilt::app {

Result<CollectedBlobs> CollectUnreferencedBlobs(storage::MetadataStore& store, storage::BlobStore& blobs,
                                                std::chrono::seconds min_age) {
  // Blobs first, references second: a blob stored and referenced in between
  // is then seen as referenced (or as young), never removed.
  auto present = blobs.List();
  if (!present.ok()) return present.error();
  auto referenced = store.ListReferencedBlobs();
  if (!referenced.ok()) return referenced.error();
  std::sort(referenced->begin(), referenced->end());
  const std::time_t cutoff = std::time(nullptr) - static_cast<std::time_t>(min_age.count());
  CollectedBlobs collected;
  for (const auto& blob : *present) {
    if (std::binary_search(referenced->begin(), referenced->end(), blob.sha256)) continue;
    auto path = blobs.Path(blob.sha256);
    if (!path.ok()) continue;  // removed meanwhile
    struct stat st {};
    if (::stat(path->c_str(), &st) != 0) continue;
    if (st.st_mtime > cutoff) {
      ++collected.kept_young;
      continue;
    }
    if (auto removed = blobs.Remove(blob.sha256); !removed.ok()) {
      spdlog::warn("blob {}: not removed: {}", blob.sha256, removed.error().message);
      continue;
    }
    ++collected.removed;
    collected.bytes += blob.size;
  }
  if (collected.removed > 0) {
    spdlog::info("blobs: removed {} no record refers to ({} bytes)", collected.removed, collected.bytes);
  }
  return collected;
}

}  // namespace asbuilt::app
