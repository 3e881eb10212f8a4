#include "clients/cli/job_input_spec.h"

#include <fmt/format.h>

namespace asbuilt::cli {
namespace {

constexpr std::string_view kDatasetPrefix = "ds_";
constexpr std::string_view kJobPrefix = "job_";

grpc::Status BadInput(std::string_view text, std::string_view why) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                      fmt::format("input '{}': {}; expected a dataset id (ds_...) or JOB_ID:ARTIFACT "
                                  "(e.g. job_123:cloud.ply)",
                                  text, why));
}

}  // namespace

grpc::Status ParseJobInput(std::string_view text, v1::JobInput* input) {
  if (text.starts_with(kDatasetPrefix)) {
    if (text.find(':') != std::string_view::npos) return BadInput(text, "a dataset id has no ':'");
    if (text.size() == kDatasetPrefix.size()) return BadInput(text, "the dataset id is empty after ds_");
    input->set_dataset_id(std::string(text));
    return grpc::Status::OK;
  }
  if (text.starts_with(kJobPrefix)) {
    const size_t colon = text.find(':');
    if (colon == std::string_view::npos) return BadInput(text, "a job input needs ':ARTIFACT'");
    const std::string_view job_id = text.substr(0, colon);
    const std::string_view artifact = text.substr(colon + 1);
    if (job_id.size() == kJobPrefix.size()) return BadInput(text, "the job id is empty after job_");
    if (artifact.empty()) return BadInput(text, "the artifact name after ':' is empty");
    input->mutable_artifact()->set_job_id(std::string(job_id));
    input->mutable_artifact()->set_artifact_name(std::string(artifact));
    return grpc::Status::OK;
  }
  return BadInput(text, "not an id");
}

std::string FormatJobInput(const v1::JobInput& input) {
  if (input.has_artifact()) return input.artifact().job_id() + ":" + input.artifact().artifact_name();
  return input.dataset_id();
}

}  // namespace asbuilt::cli
