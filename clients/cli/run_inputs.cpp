#include "clients/cli/run_inputs.h"

#include <fmt/format.h>
#include <google/protobuf/descriptor.h>

#include <algorithm>
#include <cctype>

#include "asbuilt/v1/common.pb.h"
#include "clients/cli/dataset_upload.h"
#include "clients/cli/enum_names.h"
#include "clients/cli/job_request.h"

namespace asbuilt::cli {
namespace {

namespace pb = google::protobuf;

grpc::Status Invalid(std::string message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, std::move(message));
}

std::string LowerName(const std::filesystem::path& file) {
  std::string name = file.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  return name;
}

v1::DatasetKind KindFromExtension(const std::filesystem::path& file) {
  const std::string name = LowerName(file);
  auto ends = [&name](std::string_view suffix) { return name.ends_with(suffix); };
  for (std::string_view suffix : {".ply", ".las", ".pcd", ".xyz", ".txt", ".csv", ".pts"}) {
    if (ends(suffix)) return v1::DATASET_KIND_POINT_CLOUD;
  }
  for (std::string_view suffix : {".tar", ".tgz", ".tar.gz", ".zip"}) {
    if (ends(suffix)) return v1::DATASET_KIND_IMAGE_SET;
  }
  if (ends(".ifc")) return v1::DATASET_KIND_DESIGN_MODEL;
  return v1::DATASET_KIND_UNSPECIFIED;
}

}  // namespace

grpc::Status ParseRunInput(std::string_view text, RunInput* input) {
  const size_t colon = text.find(':');
  if (colon != std::string_view::npos) {
    v1::DatasetKind kind;
    if (ParseDatasetKind(text.substr(0, colon), &kind).ok()) {
      input->kind = kind;
      input->file = std::string(text.substr(colon + 1));
      if (input->file.empty()) return Invalid(fmt::format("--in '{}': no file after the kind", text));
      return grpc::Status::OK;
    }
  }
  input->file = std::string(text);
  std::error_code ec;
  // A folder is a set of photos (packed into a tar archive for the upload).
  input->kind = std::filesystem::is_directory(input->file, ec) ? v1::DATASET_KIND_IMAGE_SET : KindFromExtension(input->file);
  if (input->kind == v1::DATASET_KIND_UNSPECIFIED) {
    return Invalid(fmt::format("--in '{}': cannot tell the dataset kind from the name; write it as KIND:FILE with "
                               "KIND one of {}",
                               text, EnumNameList(*v1::DatasetKind_descriptor(), /*skip_unspecified=*/true)));
  }
  return grpc::Status::OK;
}

v1::DatasetKind PrimaryKindOf(v1::JobType type) {
  return type == v1::JOB_TYPE_RECONSTRUCT ? v1::DATASET_KIND_IMAGE_SET : v1::DATASET_KIND_POINT_CLOUD;
}

std::string SecondaryInputField(v1::DatasetKind kind) {
  switch (kind) {
    case v1::DATASET_KIND_DESIGN_MODEL:
      return "design";
    case v1::DATASET_KIND_PIPE_CATALOG:
      return "site_catalog";
    default:
      return "";
  }
}

grpc::Status PlaceRunInputs(v1::JobType type, const std::vector<RunInput>& inputs, InputPlacement* placement) {
  const v1::DatasetKind primary_kind = PrimaryKindOf(type);
  const pb::Descriptor* params = TypedParamsDescriptor(type);
  bool have_primary = false;
  placement->secondary.clear();
  for (size_t i = 0; i < inputs.size(); ++i) {
    const RunInput& input = inputs[i];
    const std::string kind_name = DatasetKindName(input.kind);
    if (input.kind == primary_kind) {
      if (have_primary) {
        return Invalid(fmt::format("{} takes one {} input; got {} and {}", JobTypeName(type), kind_name,
                                   inputs[placement->primary].file.string(), input.file.string()));
      }
      placement->primary = i;
      have_primary = true;
      continue;
    }
    const std::string field = SecondaryInputField(input.kind);
    const pb::FieldDescriptor* slot = field.empty() || !params ? nullptr : params->FindFieldByName(field);
    if (!slot || slot->message_type() != v1::JobInput::descriptor()) {
      return Invalid(fmt::format("{}: a {} has no place in a {} job (it takes a {})", input.file.string(), kind_name,
                                 JobTypeName(type), DatasetKindName(primary_kind)));
    }
    for (const auto& [index, taken] : placement->secondary) {
      if (taken == field) {
        return Invalid(fmt::format("{} takes one {}; got {} and {}", JobTypeName(type), kind_name,
                                   inputs[index].file.string(), input.file.string()));
      }
    }
    placement->secondary.emplace_back(i, field);
  }
  if (!have_primary) {
    return Invalid(fmt::format("{} needs a {} input (--in FILE)", JobTypeName(type), DatasetKindName(primary_kind)));
  }
  return grpc::Status::OK;
}

grpc::Status SetSecondaryInput(const std::string& field, const std::string& dataset_id, v1::SubmitJobRequest* request) {
  pb::Message* params = MutableTypedParams(request->type(), request->mutable_params());
  const pb::FieldDescriptor* slot = params ? params->GetDescriptor()->FindFieldByName(field) : nullptr;
  if (!slot) return Invalid(fmt::format("{} has no parameter '{}'", JobTypeName(request->type()), field));
  const pb::Reflection* reflection = params->GetReflection();
  if (reflection->HasField(*params, slot)) {
    return Invalid(fmt::format("{} is given twice: by a file (--in/--catalog) and by --set/--params", field));
  }
  v1::JobInput input;
  input.set_dataset_id(dataset_id);
  reflection->MutableMessage(params, slot)->CopyFrom(input);
  return grpc::Status::OK;
}

}  // namespace asbuilt::cli
