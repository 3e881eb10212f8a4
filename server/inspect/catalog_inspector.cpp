#include "server/inspect/catalog_inspector.h"

#include <set>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "core/catalog/catalog_reader.h"
#include "server/inspect/content_sniffer.h"
#include "server/inspect/utf8_text.h"

namespace asbuilt::inspect {

Result<v1::DatasetMetadata> InspectPipeCatalog(const std::filesystem::path& file) {
  auto content = SniffContent(file);
  if (!content.ok()) return content.error();
  if (*content == ContentKind::kEmpty) {
    return MakeError(ErrorCode::kInvalidData, file.string() + ": byte 0: file is empty");
  }
  if (*content != ContentKind::kText && *content != ContentKind::kJson) {
    return WrongKindError(file, *content, "a pipe catalog (CSV or JSON of pipe sizes)");
  }
  auto read = catalog::ReadPipeCatalogFile(file);
  if (!read.ok()) return read.error();
  v1::DatasetMetadata metadata;
  metadata.set_format(*content == ContentKind::kJson ? "json" : "csv");
  v1::PipeCatalogMetadata* m = metadata.mutable_pipe_catalog();
  m->set_size_count(static_cast<uint32_t>(read->catalog.size()));
  std::set<std::string> seen;
  for (const catalog::PipeSize& size : read->catalog.sizes()) {
    if (seen.insert(size.standard).second) m->add_standards(SanitizeUtf8(size.standard));
  }
  return metadata;
}

}  // namespace asbuilt::inspect
