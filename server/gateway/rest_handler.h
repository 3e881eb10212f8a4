// Answers one REST/JSON request by forwarding it to its gRPC method: unary
// calls as JSON, WatchJob as newline-delimited JSON written as events
// arrive, downloads as the raw bytes streamed chunk by chunk.
#pragma once

#include "server/gateway/gateway_context.h"
#include "server/gateway/rest_routes.h"

namespace asbuilt::gateway {

void HandleRest(GatewayContext& context, const RestRoute& route, const PathBindings& bindings,
                const httplib::Request& request, httplib::Response& response);

}  // namespace asbuilt::gateway
