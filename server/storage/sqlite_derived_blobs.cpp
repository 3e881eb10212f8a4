// The derived data cache of SqliteMetadataStore (metadata_store.h).
#include <algorithm>
#include <string>
#include <vector>

#include "server/storage/sha256.h"
#include "server/storage/sqlite_metadata_store.h"
#include "server/storage/sqlite_store_util.h"

namespace asbuilt::storage {
namespace {

constexpr size_t kMaxKeyBytes = 256;

Status ValidateKey(std::string_view key) {
  if (key.empty() || key.size() > kMaxKeyBytes) {
    return MakeError(ErrorCode::kInvalidArgument, "derived.key: 1.." + std::to_string(kMaxKeyBytes) + " bytes, got " +
                                                      std::to_string(key.size()));
  }
  const bool ok = std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == ':' || c == '-';
  });
  if (!ok) return MakeError(ErrorCode::kInvalidArgument, "derived.key: only [A-Za-z0-9._:-]");
  return Status::Ok();
}

}  // namespace

Status SqliteMetadataStore::PutDerivedBlob(const DerivedBlobRecord& record) {
  if (auto st = ValidateKey(record.key); !st.ok()) return st;
  if (!IsSha256Hex(record.sha256)) return MakeError(ErrorCode::kInvalidArgument, "derived.sha256: not a SHA-256");
  if (BlobMissing(record.sha256)) {
    return MakeError(ErrorCode::kFailedPrecondition, "derived " + record.key + ": blob " + record.sha256 + " is not stored");
  }
  if (auto st = CheckFitsInt64(record.size, "derived.size"); !st.ok()) return st;
  const int64_t now = Now();
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query(
        "INSERT INTO derived_blobs (key, sha256, size, created_at, last_used_at) VALUES (?1, ?2, ?3, ?4, ?4) "
        "ON CONFLICT(key) DO UPDATE SET sha256 = ?2, size = ?3, created_at = ?4, last_used_at = ?4");
    if (!q.ok()) return q.error();
    q->Bind(1, record.key).Bind(2, record.sha256).Bind(3, static_cast<int64_t>(record.size)).Bind(4, now);
    return q->Run();
  });
}

Result<std::optional<DerivedBlobRecord>> SqliteMetadataStore::GetDerivedBlob(std::string_view key) {
  if (auto st = ValidateKey(key); !st.ok()) return st.error();
  std::optional<DerivedBlobRecord> found;
  const int64_t now = Now();
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("SELECT key, sha256, size, created_at FROM derived_blobs WHERE key = ?");
    if (!q.ok()) return q.error();
    q->Bind(1, key);
    auto row = q->Step();
    if (!row.ok()) return row.error();
    if (!*row) return Status::Ok();
    DerivedBlobRecord r;
    r.key = q->Text(0);
    r.sha256 = q->Text(1);
    r.size = static_cast<uint64_t>(q->Int(2));
    r.created_at_us = q->Int(3);
    r.last_used_at_us = now;
    found = std::move(r);
    auto touch = c.Query("UPDATE derived_blobs SET last_used_at = ? WHERE key = ?");
    if (!touch.ok()) return touch.error();
    return touch->Bind(1, now).Bind(2, key).Run();
  });
  if (!st.ok()) return st.error();
  return found;
}

Result<int> SqliteMetadataStore::PruneDerivedBlobs(uint64_t max_bytes) {
  int pruned = 0;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("SELECT key, size FROM derived_blobs ORDER BY last_used_at DESC, key");
    if (!q.ok()) return q.error();
    uint64_t kept = 0;
    bool full = false;  // strictly least recently used: once one does not fit, all older ones go
    std::vector<std::string> drop;
    while (true) {
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) break;
      const auto size = static_cast<uint64_t>(q->Int(1));
      if (!full && kept + size <= max_bytes) {
        kept += size;
      } else {
        full = true;
        drop.push_back(q->Text(0));
      }
    }
    for (const auto& key : drop) {
      auto del = c.Query("DELETE FROM derived_blobs WHERE key = ?");
      if (!del.ok()) return del.error();
      if (auto run = del->Bind(1, key).Run(); !run.ok()) return run;
      ++pruned;
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return pruned;
}

}  // namespace asbuilt::storage
