// The seed files the job documentation shows, besides protobuf's JSON array
// of SeedGroup (which every API speaks):
//   fit_pipes: {"objects": [{"id": "P7", "picks": [[x, y, z], ...]}, ...]}
//              several picks in one object mean one pipe;
//   measure / segment: {"ground": [x, y, z], "component": [x, y, z]}.
// Coordinates are the cloud's own (possibly georeferenced), kept as doubles.
#pragma once

#include <grpcpp/support/status.h>

#include <nlohmann/json_fwd.hpp>
#include <string_view>
#include <vector>

#include "asbuilt/v1/jobs.pb.h"

namespace asbuilt::cli {

// `document` is a JSON object; errors name `source` and the element
// (e.g. "picks.json: objects[2].picks[0]: expected [x, y, z] of 3 finite numbers").
grpc::Status ParseSeedShorthand(const nlohmann::json& document, std::string_view source,
                                std::vector<v1::SeedGroup>* seeds);

}  // namespace asbuilt::cli
