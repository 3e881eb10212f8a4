// Removes blobs that no dataset or artifact refers to any more (a deleted
// dataset, an upload refused after it was stored, an interrupted job run's
// artifacts). Only blobs older than `min_age` go: a blob is written a moment
// before the record that refers to it (upload completion, artifact write),
// so a young unreferenced blob may be about to be used.
#pragma once

#include <chrono>
#include <cstdint>

#include "core/common/error.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::app {

struct CollectedBlobs {
  int removed = 0;
  uint64_t bytes = 0;
  int kept_young = 0;  // unreferenced but younger than min_age
};

Result<CollectedBlobs> CollectUnreferencedBlobs(storage::MetadataStore& store, storage::BlobStore& blobs,
                                                std::chrono::seconds min_age = std::chrono::hours(1));

}  // namespace asbuilt::app
