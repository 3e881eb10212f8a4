// The metadata database's schema as numbered migrations. schema_version
// holds the newest applied; Migrate applies the missing ones in order, each in
// its own transaction, and refuses a database from a newer server.
#pragma once

#include "core/common/error.h"
#include "server/storage/sqlite_connection.h"

namespace asbuilt::storage {

// The version this build writes.
int LatestSchemaVersion();
Status MigrateSchema(SqliteConnection& connection);
Result<int> ReadSchemaVersion(SqliteConnection& connection);

}  // namespace asbuilt::storage
