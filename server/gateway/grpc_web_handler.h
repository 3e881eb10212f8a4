// Answers one gRPC-web call (POST /asbuilt.v1.<Service>/<Method> with
// Content-Type application/grpc-web[+proto] or application/grpc-web-text
// [+proto]) by forwarding its one request message as raw bytes and framing
// the responses: data frames as they arrive, then a trailers frame with
// grpc-status and grpc-message. A call that fails before any message is
// answered "trailers-only": grpc-status in the HTTP headers, empty body.
// Client-streaming methods (UploadDataset) cannot be called from a browser:
// UNIMPLEMENTED, pointing to CreateUpload + UploadChunk.
#pragma once

#include "server/gateway/gateway_context.h"

namespace asbuilt::gateway {

// True for the Content-Types of gRPC-web (binary and text).
bool IsGrpcWebMediaType(const std::string& media_type);

void HandleGrpcWeb(GatewayContext& context, const httplib::Request& request, httplib::Response& response);

}  // namespace asbuilt::gateway
