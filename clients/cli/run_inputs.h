// Which dataset kind each `asbuilt run --in FILE` is, and where in the job
// it goes: "kind:FILE" says it explicitly; otherwise the extension and the
// job type decide (.ply/.las/.pcd/.xyz/.txt/.csv: point cloud; .tar/.tgz/
// .tar.gz/.zip or a folder (of JPEGs): image set; .ifc: design model; --catalog FILE: pipe
// catalog; --design FILE: design model). The job's primary input is the one of its primary kind
// (reconstruct: the image set, every other type: the point cloud); a design
// model or pipe catalog goes to the JobInput field of the parameters that
// takes it (design, site_catalog).
#pragma once

#include <grpcpp/support/status.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"

namespace asbuilt::cli {

struct RunInput {
  std::filesystem::path file;
  v1::DatasetKind kind = v1::DATASET_KIND_UNSPECIFIED;
};

// INVALID_ARGUMENT naming the argument when the kind cannot be told (e.g.
// a .json, which may be a catalog or a design model's dimensions).
grpc::Status ParseRunInput(std::string_view text, RunInput* input);

v1::DatasetKind PrimaryKindOf(v1::JobType type);

// The parameters' field (of type JobInput) that takes a secondary input of
// `kind`, e.g. "design" for a design model; empty when the kind has none.
std::string SecondaryInputField(v1::DatasetKind kind);

// Where each input goes: the index of the primary input, and for each
// other input the parameter field it fills. INVALID_ARGUMENT when the job
// lacks its primary input, gets two, or an input has no place in this type.
struct InputPlacement {
  size_t primary = 0;
  std::vector<std::pair<size_t, std::string>> secondary;  // input index, params field
};
grpc::Status PlaceRunInputs(v1::JobType type, const std::vector<RunInput>& inputs, InputPlacement* placement);

// Sets the JobInput field `field` of the type's parameters to the dataset
// id; INVALID_ARGUMENT if --set/--params already set it.
grpc::Status SetSecondaryInput(const std::string& field, const std::string& dataset_id, v1::SubmitJobRequest* request);

}  // namespace asbuilt::cli
