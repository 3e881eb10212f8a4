#include "clients/cli/output_format.h"

#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>

#include <cstdio>
#include <ctime>

#include "clients/cli/enum_names.h"
#include "clients/cli/job_request.h"
#include "clients/cli/progress_bar.h"

namespace asbuilt::cli {
namespace {

namespace pb = google::protobuf;

std::string DatasetKindName(v1::DatasetKind kind) { return ShortEnumName(*v1::DatasetKind_descriptor(), kind); }

std::string MetadataSummary(const v1::DatasetMetadata& metadata) {
  switch (metadata.details_case()) {
    case v1::DatasetMetadata::kPointCloud:
      return fmt::format("{} points", metadata.point_cloud().point_count());
    case v1::DatasetMetadata::kImageSet:
      return fmt::format("{} images, {} with GPS", metadata.image_set().image_count(),
                         metadata.image_set().images_with_gps());
    case v1::DatasetMetadata::kDesignModel:
      return fmt::format("{}, {} entities", metadata.design_model().schema(), metadata.design_model().entity_count());
    case v1::DatasetMetadata::kPipeCatalog:
      return fmt::format("{} sizes", metadata.pipe_catalog().size_count());
    case v1::DatasetMetadata::DETAILS_NOT_SET:
      break;
  }
  return "";
}

}  // namespace

std::string MessageToJson(const pb::Message& message) {
  pb::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  std::string json;
  pb::util::Status status = pb::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) return fmt::format("{{\"error\": \"cannot print {} as JSON\"}}", message.GetDescriptor()->full_name());
  while (!json.empty() && json.back() == '\n') json.pop_back();
  return json;
}

void PrintJson(const pb::Message& message) { PrintJsonText(MessageToJson(message)); }

void PrintJsonText(const std::string& json) {
  std::fputs(json.c_str(), stdout);
  std::fputs("\n", stdout);
  std::fflush(stdout);
}

std::string FormatTimestamp(const pb::Timestamp& time) {
  if (time.seconds() == 0 && time.nanos() == 0) return "-";
  const std::time_t seconds = static_cast<std::time_t>(time.seconds());
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%SZ", &utc);
  return text;
}

std::string DatasetTableHeader() {
  return fmt::format("{:<36}  {:<12}  {:>10}  {:<20}  {}", "ID", "KIND", "SIZE", "CREATED", "NAME");
}

std::string DatasetTableRow(const v1::Dataset& dataset) {
  return fmt::format("{:<36}  {:<12}  {:>10}  {:<20}  {}", dataset.id(), DatasetKindName(dataset.kind()),
                     FormatBytes(dataset.size_bytes()), FormatTimestamp(dataset.create_time()), dataset.name());
}

std::string DatasetDetails(const v1::Dataset& dataset) {
  std::string text = fmt::format("id:       {}\nname:     {}\nkind:     {}\nsize:     {} ({} bytes)\nsha256:   {}\n"
                                 "created:  {}\nformat:   {}\n",
                                 dataset.id(), dataset.name(), DatasetKindName(dataset.kind()),
                                 FormatBytes(dataset.size_bytes()), dataset.size_bytes(), dataset.sha256(),
                                 FormatTimestamp(dataset.create_time()), dataset.metadata().format());
  const std::string summary = MetadataSummary(dataset.metadata());
  if (!summary.empty()) text += fmt::format("content:  {}\n", summary);
  if (dataset.metadata().has_point_cloud() && dataset.metadata().point_cloud().has_bounds()) {
    const v1::Bounds& b = dataset.metadata().point_cloud().bounds();
    text += fmt::format("bounds:   [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}]\n", b.min().x(), b.min().y(),
                        b.min().z(), b.max().x(), b.max().y(), b.max().z());
  }
  if (dataset.has_provenance() && !dataset.provenance().job_id().empty()) {
    text += fmt::format("from:     {}:{}\n", dataset.provenance().job_id(), dataset.provenance().artifact_name());
  }
  return text;
}

std::string JobTableHeader() {
  return fmt::format("{:<38}  {:<11}  {:<10}  {:>4}  {:<20}  {}", "ID", "TYPE", "STATE", "DONE", "CREATED", "STAGE");
}

std::string JobTableRow(const v1::Job& job) {
  return fmt::format("{:<38}  {:<11}  {:<10}  {:>3.0f}%  {:<20}  {}", job.id(), JobTypeName(job.type()),
                     JobStateName(job.state()), job.fraction() * 100.0, FormatTimestamp(job.create_time()),
                     job.stage());
}

std::string FormatJobError(const v1::ErrorInfo& error) {
  std::string text = fmt::format("{}: {}", ShortEnumName(*v1::ErrorCode_descriptor(), error.code()), error.reason());
  if (!error.stage().empty()) text += fmt::format(" (stage {})", error.stage());
  return text;
}

std::string JobDetails(const v1::Job& job) {
  std::string text = fmt::format("id:        {}\ntype:      {}\nstate:     {}\nstage:     {}\nprogress:  {:.0f}%\n"
                                 "created:   {}\nstarted:   {}\nfinished:  {}\nattempts:  {}\n",
                                 job.id(), JobTypeName(job.type()), JobStateName(job.state()), job.stage(),
                                 job.fraction() * 100.0, FormatTimestamp(job.create_time()),
                                 FormatTimestamp(job.start_time()), FormatTimestamp(job.finish_time()), job.attempts());
  if (!job.spec().name().empty()) text += fmt::format("name:      {}\n", job.spec().name());
  if (job.has_error() && job.error().code() != v1::ERROR_CODE_UNSPECIFIED) {
    text += fmt::format("error:     {}\n", FormatJobError(job.error()));
  }
  for (const v1::Artifact& artifact : job.artifacts()) {
    text += fmt::format("artifact:  {:<24} {:>10}  {}  {}\n", artifact.name(), FormatBytes(artifact.size_bytes()),
                        artifact.media_type(), artifact.sha256());
  }
  for (const std::string& dataset_id : job.output_dataset_ids()) text += fmt::format("dataset:   {}\n", dataset_id);
  for (const v1::JobMessage& message : job.messages()) {
    text += fmt::format("message:   [{}] {}: {}\n", ShortEnumName(*v1::MessageLevel_descriptor(), message.level()),
                        message.stage(), message.text());
  }
  return text;
}

int ReportFailure(const grpc::Status& status) {
  std::fputs(fmt::format("asbuilt: {}: {}\n", StatusCodeName(status.error_code()), status.error_message()).c_str(),
             stderr);
  return ToInt(ExitCodeForStatus(status.error_code()));
}

}  // namespace asbuilt::cli
