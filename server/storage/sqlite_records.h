// Rows of the metadata database read back into records (one place that
// knows the column lists). Each Load returns nullopt for an absent id.
#pragma once

#include <optional>
#include <string_view>

#include "core/common/error.h"
#include "server/storage/metadata_store.h"
#include "server/storage/sqlite_connection.h"

namespace asbuilt::storage {

Result<std::optional<DatasetRecord>> LoadDataset(SqliteConnection& c, std::string_view id);
Result<std::optional<UploadRecord>> LoadUpload(SqliteConnection& c, std::string_view id);
Result<std::optional<JobRecord>> LoadJob(SqliteConnection& c, std::string_view id);
Result<std::optional<ArtifactRecord>> LoadArtifact(SqliteConnection& c, std::string_view id);
Result<std::optional<ApiTokenRecord>> LoadApiTokenByHash(SqliteConnection& c, std::string_view token_sha256);

// The inverse of ErrorCodeName (kInternal for an unknown name).
ErrorCode ErrorCodeFromName(std::string_view name);

}  // namespace asbuilt::storage
