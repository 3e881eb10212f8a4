// A job's result registered as a new dataset (preprocess: the cleaned
// cloud), pointing at the blob of one of the job's artifacts and carrying
// its provenance (source job and artifact), so it can be listed, fetched
// and used as any upload is.
#pragma once

#include <string>
#include <string_view>

#include "core/common/error.h"
#include "server/jobs/job_handler.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::handlers {

// `base` + `suffix`, with `base` cut (at a UTF-8 character boundary, then
// without trailing white space) so the whole fits storage::kMaxNameBytes.
// Falls back to `fallback` when the result is not a valid display name.
std::string DerivedName(std::string_view base, std::string_view suffix, std::string_view fallback);

struct OutputDataset {
  std::string id;    // "" = a new ds_ id
  std::string name;  // display name (ValidateName)
  storage::DatasetKind kind = storage::DatasetKind::kPointCloud;
  std::string file_name;  // the dataset file's display name
  std::string metadata;   // serialized v1::DatasetMetadata
};

// Inserts the dataset: owner = the job's owner, files[0] = the artifact's
// blob, source_job_id / source_artifact = the job and the artifact.
Result<storage::DatasetRecord> RegisterOutputDataset(jobs::JobContext& context, const OutputDataset& output,
                                                     const storage::ArtifactRecord& artifact);

}  // namespace asbuilt::handlers
