#include "server/handlers/output_dataset.h"

#include "server/storage/safe_names.h"

namespace asbuilt::handlers {
namespace {

bool IsContinuationByte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

bool IsAsciiSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace

std::string DerivedName(std::string_view base, std::string_view suffix, std::string_view fallback) {
  if (suffix.size() < storage::kMaxNameBytes) {
    size_t keep = std::min(base.size(), storage::kMaxNameBytes - suffix.size());
    // Never cut a multi-byte character in two: back up to its lead byte.
    while (keep > 0 && keep < base.size() && IsContinuationByte(base[keep])) --keep;
    while (keep > 0 && IsAsciiSpace(base[keep - 1])) --keep;
    std::string name(base.substr(0, keep));
    name += suffix;
    if (storage::ValidateName(name, "name").ok()) return name;
  }
  return std::string(fallback);
}

Result<storage::DatasetRecord> RegisterOutputDataset(jobs::JobContext& context, const OutputDataset& output,
                                                     const storage::ArtifactRecord& artifact) {
  storage::DatasetRecord record;
  record.id = output.id.empty() ? storage::NewId(storage::IdKind::kDataset) : output.id;
  record.name = output.name;
  record.kind = output.kind;
  record.owner = context.job().owner;
  storage::DatasetFile file;
  file.name = output.file_name;
  file.sha256 = artifact.sha256;
  file.size = artifact.size;
  file.media_type = artifact.media_type;
  record.files.push_back(std::move(file));
  record.metadata = output.metadata;
  record.source_job_id = context.job().id;
  record.source_artifact = artifact.name;
  return context.store().InsertDataset(std::move(record));
}

}  // namespace asbuilt::handlers
