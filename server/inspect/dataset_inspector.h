// Reads what the server stores about an uploaded file (DatasetMetadata in
// datasets.proto): the format detected from the content and, per kind, point
// count / bounds / attributes / CRS, image count and GPS presence, IFC schema
// and entity counts, or pipe catalog sizes. Runs once when an upload
// completes (and when a job registers a dataset), on the complete file.
//
// A file that is not a valid dataset of `kind` is kInvalidData (or
// kUnsupportedFormat for LAZ/E57) with the file, byte offset and reason, so
// the upload is refused before anything is listed.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::v1 {
class DatasetMetadata;  // asbuilt/v1/datasets.pb.h
}

namespace asbuilt::inspect {

Result<v1::DatasetMetadata> InspectDataset(storage::DatasetKind kind, const std::filesystem::path& file,
                                           const Progress& progress = {});

// The media type stored with a file of the detected format (the
// DatasetMetadata.format names). PLY, PCD and LAS have no IANA registration;
// these are the types in common use:
//   "ply"  -> "application/x-ply"        "las"  -> "application/vnd.las"
//   "pcd"  -> "application/x-pcd"        "xyz"  -> "text/plain" (text clouds)
//   "tar"  -> "application/x-tar"        "tgz"  -> "application/gzip"
//   "zip"  -> "application/zip"          "ifc"  -> "application/x-step"
//   "json" -> "application/json"         "csv"  -> "text/csv"
// "application/octet-stream" for anything else.
std::string MediaTypeForFormat(std::string_view format);

}  // namespace asbuilt::inspect
