// libFuzzer target over everything the gateway parses from a client before
// any service sees it: grpc-web frames, base64 (grpc-web-text, -bin
// headers), grpc-timeout and metadata headers, REST paths, query values and
// JSON bodies. Each must either succeed or fail with a typed error, never
// crash, and the encoders must round-trip.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"
#include "server/gateway/api_methods.h"
#include "server/gateway/call_metadata.h"
#include "server/gateway/grpc_web_framing.h"
#include "server/gateway/json_transcoding.h"
#include "server/gateway/rest_routes.h"

namespace {

using asbuilt::Result;
using namespace asbuilt::gateway;

void Check(bool condition) {
  if (!condition) std::abort();
}

void FuzzFraming(const std::string& input) {
  Result<std::vector<GrpcWebFrame>> frames = ParseGrpcWebFrames(input, 1 << 16);
  if (frames.ok()) {
    std::string again;
    for (const GrpcWebFrame& frame : *frames) again += EncodeGrpcWebFrame(frame.flags, frame.payload);
    Check(again == input);
  }
  Check(*Base64Decode(Base64Encode(input)) == input);
  (void)Base64Decode(input);
  Check(PercentDecodeGrpcMessage(PercentEncodeGrpcMessage(input)) == input);
}

void FuzzHeaders(const std::string& input) {
  CallSetup setup;
  (void)CallSetupFromHeaders({{"grpc-timeout", input}, {"x-data-bin", input}, {"x-note", input}, {input, "v"}},
                             std::chrono::system_clock::now(), &setup);
}

void FuzzRest(const std::string& input) {
  const std::string path = "/v1/" + input;
  for (const char* method : {"GET", "POST", "PUT", "DELETE"}) {
    const RouteLookup lookup = FindRestRoute(method, path);
    if (lookup.route == nullptr) continue;
    std::unique_ptr<google::protobuf::Message> request = NewRequest(*lookup.route->descriptor);
    (void)BuildRestRequest(*lookup.route, lookup.bindings, {}, input, request.get());
  }
  const RouteLookup submit = FindRestRoute("POST", "/v1/jobs");
  asbuilt::v1::SubmitJobRequest job;
  (void)BuildRestRequest(*submit.route, {}, {}, input, &job);
  const RouteLookup list = FindRestRoute("GET", "/v1/datasets");
  asbuilt::v1::ListDatasetsRequest datasets;
  (void)BuildRestRequest(*list.route, {}, {{"pageSize", input}, {"kind", input}, {"namePrefix", input}}, "", &datasets);
  const RouteLookup chunk = FindRestRoute("PUT", "/v1/uploads/u");
  asbuilt::v1::UploadChunkRequest upload;
  (void)BuildRestRequest(*chunk.route, {{"upload_id", input}}, {{"offset", input}}, input, &upload);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string input(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0: FuzzFraming(input); break;
    case 1: FuzzHeaders(input); break;
    default: FuzzRest(input); break;
  }
  return 0;
}
