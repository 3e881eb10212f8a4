// A SubmitJobRequest from the command line: the job type by name, its typed
// parameters from a JSON file and/or --set flags, seed picks from a JSON
// file, priority and name. Shared by `submit` and `run`, so both take the
// same parameters.
#pragma once

#include <grpcpp/support/status.h>

#include <string>
#include <string_view>
#include <vector>

#include "asbuilt/v1/jobs.pb.h"

namespace google::protobuf {
class Message;
}

namespace asbuilt::cli {

// "preprocess" <-> JOB_TYPE_PREPROCESS (the JobType values, lower case).
grpc::Status ParseJobType(std::string_view name, v1::JobType* type);
std::string JobTypeName(v1::JobType type);
std::vector<std::string> JobTypeNames();
std::string JobStateName(v1::JobState state);

// The parameter message of `type` inside JobParams (PreprocessParams for
// preprocess), found by the oneof field named like the type; selecting it
// sets the oneof. Null for JOB_TYPE_UNSPECIFIED or a type without one.
google::protobuf::Message* MutableTypedParams(v1::JobType type, v1::JobParams* params);
const google::protobuf::Descriptor* TypedParamsDescriptor(v1::JobType type);

struct JobParamsFlags {
  std::string params_file;        // protobuf JSON of the type's message
  std::vector<std::string> sets;  // FIELD=VALUE, applied after the file
  std::string seeds_file;         // JSON array of SeedGroup
  int priority = 0;
  std::string name;
};

// Fills type, params, seeds, priority and name (inputs are the caller's).
// NOT_FOUND for a missing file; INVALID_ARGUMENT naming the file or field.
grpc::Status ApplyJobParamsFlags(v1::JobType type, const JobParamsFlags& flags, v1::SubmitJobRequest* request);

// A JSON array of SeedGroup in protobuf's JSON mapping, e.g.
// [{"objectId": "P7", "points": [{"x": 500001.2, "y": 4000002.5, "z": 101.0}]}],
// or the short forms of seeds_shorthand.h ({"objects": ...}, {"ground": ...}).
// `source` names the file in errors (with the byte offset or element index).
grpc::Status ParseSeedsJson(std::string_view json, std::string_view source, std::vector<v1::SeedGroup>* seeds);

}  // namespace asbuilt::cli
