// The REST/JSON face of the API: one row per RPC, written from the "REST:"
// comment above it in proto/asbuilt/v1/*.proto (keep the two in step; the
// test checks that every row names a real method and that every RPC but the
// client-streaming UploadDataset has a row).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "server/gateway/path_template.h"

namespace google::protobuf {
class MethodDescriptor;
}

namespace asbuilt::gateway {

enum class RequestBody {
  kNone,      // everything comes from the path and the query
  kJson,      // the whole request message as JSON (an empty body is "{}")
  kRawBytes,  // the body's bytes go into one bytes field (the upload chunk)
};

enum class ResponseBody {
  kJson,      // unary: the response message as JSON
  kNdjson,    // server-streaming: one JSON message per line, as they arrive
  kRawBytes,  // server-streaming DataChunks: their data, concatenated
};

// A query parameter: its name in the URL (lowerCamelCase, as the JSON
// mapping spells the field) and the request field it sets.
struct QueryParameter {
  std::string name;
  std::string field_path;  // "page_size", "chunk.offset"
};

struct RestRoute {
  std::string method;          // "GET", "POST", "PUT", "DELETE"
  PathTemplate path;           // variables are request field paths
  std::string grpc_method;     // "/asbuilt.v1.JobService/CancelJob"
  RequestBody body = RequestBody::kNone;
  std::string raw_body_field;  // kRawBytes: the bytes field, e.g. "chunk.data"
  std::vector<QueryParameter> query;
  ResponseBody response = ResponseBody::kJson;
  const google::protobuf::MethodDescriptor* descriptor = nullptr;

  // "GET /v1/jobs/{id}": the metrics label and what errors name.
  std::string Label() const { return method + " " + path.text(); }
};

// The table, built once (it aborts at start-up if a row names no method,
// which the tests catch).
const std::vector<RestRoute>& RestRoutes();

struct RouteLookup {
  const RestRoute* route = nullptr;  // set when path and method match
  PathBindings bindings;
  // When the path matches rows of other methods only: "GET, DELETE" (405).
  std::string allowed_methods;
};

// HEAD is looked up as GET (the response has no body).
RouteLookup FindRestRoute(std::string_view http_method, std::string_view path);

}  // namespace asbuilt::gateway
