// REST <-> protobuf: builds a request message from the path bindings, the
// query and the body of an HTTP call, and writes messages as JSON, both by
// protobuf's JSON mapping (lowerCamelCase names, enums by name, 64-bit
// integers as strings).
#pragma once

#include <grpcpp/support/status.h>

#include <map>
#include <string>
#include <string_view>

#include "server/gateway/path_template.h"
#include "server/gateway/rest_routes.h"

namespace google::protobuf {
class Message;
}

namespace asbuilt::gateway {

// The decoded query string (httplib::Params is this type).
using QueryParams = std::multimap<std::string, std::string>;

// Fills `request` (empty, of the route's input type): the body first, then
// the query, then the path (so the URL wins over the body). INVALID_ARGUMENT
// naming the problem: malformed JSON (protobuf's reason, e.g. the unknown
// field), an unknown or repeated query parameter, a value that does not fit
// its field (the parameter and the value).
grpc::Status BuildRestRequest(const RestRoute& route, const PathBindings& bindings, const QueryParams& query,
                              const std::string& body, google::protobuf::Message* request);

// Sets one scalar field, addressed by a dotted path of singular fields
// ("chunk.offset"), from its text form: decimal integers, "true"/"false",
// decimal floating point, enum value names (or numbers), strings as they
// are. `what` names the source in errors ("query parameter 'pageSize'").
grpc::Status SetFieldFromText(google::protobuf::Message* message, std::string_view field_path,
                              std::string_view text, std::string_view what);

// Sets a bytes (or string) field addressed like SetFieldFromText.
grpc::Status SetBytesField(google::protobuf::Message* message, std::string_view field_path,
                           std::string bytes);

// The message as JSON: lowerCamelCase names, enums by name, and fields at
// their default value included, so a script sees "fraction": 0 rather than
// a missing key.
std::string MessageToJson(const google::protobuf::Message& message);

}  // namespace asbuilt::gateway
