#include "clients/cli/job_request.h"

#include <fmt/format.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/json_util.h>

#include <nlohmann/json.hpp>

#include "clients/cli/enum_names.h"
#include "clients/cli/local_files.h"
#include "clients/cli/params_from_flags.h"
#include "clients/cli/seeds_shorthand.h"

namespace asbuilt::cli {
namespace {

namespace pb = google::protobuf;

grpc::Status Invalid(std::string message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, std::move(message));
}

grpc::Status ParseJsonInto(const std::string& json, std::string_view source, pb::Message* message) {
  pb::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a misspelt parameter must not be silently ignored
  pb::util::Status status = pb::util::JsonStringToMessage(json, message, options);
  if (!status.ok()) {
    return Invalid(fmt::format("{}: not valid JSON for {}: {}", source, message->GetDescriptor()->full_name(),
                               std::string(status.message())));
  }
  return grpc::Status::OK;
}

// "params.preprocess.voxel_size" and "preprocess.voxel_size" (as the
// server's errors name fields) mean "voxel_size" of PreprocessParams.
std::string StripTypePrefix(const std::string& assignment, const std::string& type_name,
                            const pb::Descriptor& descriptor) {
  for (const std::string& prefix : {fmt::format("params.{}.", type_name), fmt::format("{}.", type_name)}) {
    if (assignment.starts_with(prefix) && !descriptor.FindFieldByName(type_name)) {
      return assignment.substr(prefix.size());
    }
  }
  return assignment;
}

}  // namespace

grpc::Status ParseJobType(std::string_view name, v1::JobType* type) {
  const pb::EnumValueDescriptor* value = FindEnumValue(*v1::JobType_descriptor(), name);
  if (!value || value->number() == v1::JOB_TYPE_UNSPECIFIED) {
    return Invalid(fmt::format("unknown job type '{}'; valid types: {}", name,
                               EnumNameList(*v1::JobType_descriptor(), /*skip_unspecified=*/true)));
  }
  *type = static_cast<v1::JobType>(value->number());
  return grpc::Status::OK;
}

std::string JobTypeName(v1::JobType type) { return ShortEnumName(*v1::JobType_descriptor(), type); }

std::vector<std::string> JobTypeNames() {
  std::vector<std::string> names;
  const pb::EnumDescriptor& descriptor = *v1::JobType_descriptor();
  for (int i = 0; i < descriptor.value_count(); ++i) {
    if (descriptor.value(i)->number() != v1::JOB_TYPE_UNSPECIFIED) names.push_back(ShortEnumName(*descriptor.value(i)));
  }
  return names;
}

std::string JobStateName(v1::JobState state) { return ShortEnumName(*v1::JobState_descriptor(), state); }

const pb::Descriptor* TypedParamsDescriptor(v1::JobType type) {
  const pb::FieldDescriptor* field = v1::JobParams::descriptor()->FindFieldByName(JobTypeName(type));
  return field && field->message_type() ? field->message_type() : nullptr;
}

pb::Message* MutableTypedParams(v1::JobType type, v1::JobParams* params) {
  const pb::FieldDescriptor* field = v1::JobParams::descriptor()->FindFieldByName(JobTypeName(type));
  if (!field || !field->message_type()) return nullptr;
  return params->GetReflection()->MutableMessage(params, field);
}

grpc::Status ParseSeedsJson(std::string_view json, std::string_view source, std::vector<v1::SeedGroup>* seeds) {
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(json);
  } catch (const nlohmann::json::parse_error& e) {
    return Invalid(fmt::format("{}: byte {}: not valid JSON: {}", source, e.byte, e.what()));
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double's range
    return Invalid(fmt::format("{}: not valid JSON: {}", source, e.what()));
  }
  if (document.is_object()) return ParseSeedShorthand(document, source, seeds);
  if (!document.is_array()) {
    return Invalid(fmt::format("{}: expected a JSON array of seed groups ([{{\"objectId\": ..., \"points\": [...]}}]) "
                               "or an object ({{\"objects\": [...]}} or {{\"ground\": ..., \"component\": ...}}), "
                               "got a {}",
                               source, document.type_name()));
  }
  seeds->clear();
  for (size_t i = 0; i < document.size(); ++i) {
    v1::SeedGroup group;
    grpc::Status status = ParseJsonInto(document[i].dump(), fmt::format("{}: seed group {}", source, i), &group);
    if (!status.ok()) return status;
    seeds->push_back(std::move(group));
  }
  return grpc::Status::OK;
}

grpc::Status ApplyJobParamsFlags(v1::JobType type, const JobParamsFlags& flags, v1::SubmitJobRequest* request) {
  request->set_type(type);
  pb::Message* params = MutableTypedParams(type, request->mutable_params());
  if (!params) return Invalid(fmt::format("job type {} has no parameter message", JobTypeName(type)));
  if (!flags.params_file.empty()) {
    std::string json;
    if (grpc::Status status = ReadTextFile(flags.params_file, &json); !status.ok()) return status;
    if (grpc::Status status = ParseJsonInto(json, flags.params_file, params); !status.ok()) return status;
  }
  const std::string type_name = JobTypeName(type);
  for (const std::string& assignment : flags.sets) {
    const std::string stripped = StripTypePrefix(assignment, type_name, *params->GetDescriptor());
    if (grpc::Status status = ApplyFieldAssignment(stripped, params); !status.ok()) return status;
  }
  if (!flags.seeds_file.empty()) {
    std::string json;
    if (grpc::Status status = ReadTextFile(flags.seeds_file, &json); !status.ok()) return status;
    std::vector<v1::SeedGroup> seeds;
    if (grpc::Status status = ParseSeedsJson(json, flags.seeds_file, &seeds); !status.ok()) return status;
    request->clear_seeds();
    for (v1::SeedGroup& group : seeds) *request->add_seeds() = std::move(group);
  }
  request->set_priority(flags.priority);
  request->set_name(flags.name);
  return grpc::Status::OK;
}

}  // namespace asbuilt::cli
