#include "server/inspect/dataset_inspector.h"

#include <array>
#include <utility>

#include "asbuilt/v1/datasets.pb.h"
#include "server/inspect/catalog_inspector.h"
#include "server/inspect/cloud_inspector.h"
#include "server/inspect/design_model_inspector.h"
#include "server/inspect/image_set_inspector.h"

namespace asbuilt::inspect {

Result<v1::DatasetMetadata> InspectDataset(storage::DatasetKind kind, const std::filesystem::path& file,
                                           const Progress& progress) {
  switch (kind) {
    case storage::DatasetKind::kPointCloud: return InspectPointCloud(file, progress);
    case storage::DatasetKind::kImageSet: return InspectImageSet(file, progress);
    case storage::DatasetKind::kDesignModel: return InspectDesignModel(file, progress);
    case storage::DatasetKind::kPipeCatalog: return InspectPipeCatalog(file);
  }
  return MakeError(ErrorCode::kInternal, "unknown dataset kind");
}

std::string MediaTypeForFormat(std::string_view format) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 10> kTypes = {{
      {"ply", "application/x-ply"},
      {"las", "application/vnd.las"},
      {"pcd", "application/x-pcd"},
      {"xyz", "text/plain"},
      {"tar", "application/x-tar"},
      {"tgz", "application/gzip"},
      {"zip", "application/zip"},
      {"ifc", "application/x-step"},
      {"json", "application/json"},
      {"csv", "text/csv"},
  }};
  for (const auto& [name, type] : kTypes) {
    if (name == format) return std::string(type);
  }
  return "application/octet-stream";
}

}  // namespace asbuilt::inspect
