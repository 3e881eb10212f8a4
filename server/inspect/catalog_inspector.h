// DatasetMetadata of a pipe catalog (CSV or JSON, core/catalog/catalog_reader.h):
// the number of sizes and the distinct standards, in first-seen order of
// the sorted catalog.
#pragma once

#include <filesystem>

#include "core/common/error.h"

namespace asbuilt::v1 {
class DatasetMetadata;
}

namespace asbuilt::inspect {

Result<v1::DatasetMetadata> InspectPipeCatalog(const std::filesystem::path& file);

}  // namespace asbuilt::inspect
