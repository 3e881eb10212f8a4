#include "server/gateway/grpc_web_handler.h"

#include <google/protobuf/descriptor.h>

#include <memory>

#include "server/gateway/api_methods.h"
#include "server/gateway/grpc_web_framing.h"

namespace asbuilt::gateway {
namespace {

enum class Encoding { kBinary, kText };

struct WebCall {
  Encoding encoding = Encoding::kBinary;
  const google::protobuf::MethodDescriptor* method = nullptr;
};

const char* ResponseType(Encoding encoding) {
  return encoding == Encoding::kText ? "application/grpc-web-text+proto" : "application/grpc-web+proto";
}

std::string Encode(Encoding encoding, const std::string& bytes) {
  return encoding == Encoding::kText ? Base64Encode(bytes) : bytes;
}

// Headers from gRPC metadata: "-bin" values travel base64-encoded.
void SetMetadataHeaders(const std::multimap<std::string, std::string>& metadata, httplib::Response& response) {
  for (const auto& [key, value] : metadata) {
    const bool binary = key.size() > 4 && key.ends_with("-bin");
    response.set_header(key, binary ? Base64Encode(value) : value);
  }
}

// The call failed before any message: status in the headers, no body.
void RespondTrailersOnly(Encoding encoding, const grpc::Status& status,
                         const std::multimap<std::string, std::string>& trailing, httplib::Response& response) {
  response.status = 200;
  response.set_header("grpc-status", std::to_string(static_cast<int>(status.error_code())));
  response.set_header("grpc-message", PercentEncodeGrpcMessage(status.error_message()));
  SetMetadataHeaders(trailing, response);
  response.set_header("Content-Type", ResponseType(encoding));
  response.set_header("Content-Length", "0");
}

// The one request message of the body, or the reason there is none.
grpc::Status RequestMessage(Encoding encoding, const std::string& body, size_t max_frame_bytes, std::string* message) {
  std::string bytes;
  if (encoding == Encoding::kText) {
    Result<std::string> decoded = Base64Decode(body);
    if (!decoded.ok()) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "grpc-web-text body: " + decoded.error().message);
    }
    bytes = std::move(decoded.value());
  }
  const std::string& framed = encoding == Encoding::kText ? bytes : body;
  Result<std::vector<GrpcWebFrame>> frames = ParseGrpcWebFrames(framed, max_frame_bytes);
  if (!frames.ok()) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, frames.error().message);
  int data_frames = 0;
  for (GrpcWebFrame& frame : frames.value()) {
    if (frame.flags & kGrpcWebTrailerFrame) continue;  // a client's trailers carry nothing we use
    if (frame.flags & kGrpcWebCompressedFlag) {
      return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                          "grpc-web: compressed frames are not supported (send grpc-encoding identity)");
    }
    if (frame.flags != kGrpcWebDataFrame) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          "grpc-web: unknown frame flags " + std::to_string(frame.flags));
    }
    ++data_frames;
    *message = std::move(frame.payload);
  }
  if (data_frames != 1) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "grpc-web: the call takes exactly one request message, the body has " +
                            std::to_string(data_frames));
  }
  return grpc::Status::OK;
}

grpc::Status CheckCallable(const std::string& path, const google::protobuf::MethodDescriptor* method) {
  if (method == nullptr) {
    return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "unknown method " + path);
  }
  if (method->client_streaming()) {
    return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                        path + " is client-streaming, which grpc-web cannot carry; upload with "
                               "/asbuilt.v1.DatasetService/CreateUpload and then UploadChunk per chunk");
  }
  return grpc::Status::OK;
}

// One message read ahead of committing the response, then the rest.
struct WebStream {
  std::unique_ptr<ForwardedCall> call;
  Encoding encoding = Encoding::kBinary;
  std::string first_frame;  // encoded, ready to write
  bool done = false;
};

std::string DataFrame(Encoding encoding, const grpc::ByteBuffer& message) {
  return Encode(encoding, EncodeGrpcWebFrame(kGrpcWebDataFrame, FromByteBuffer(message)));
}

std::string TrailersFrame(Encoding encoding, ForwardedCall& call, const grpc::Status& status) {
  return Encode(encoding,
                EncodeGrpcWebFrame(kGrpcWebTrailerFrame, EncodeGrpcWebTrailers(status, call.TrailingMetadata())));
}

void RespondUnary(std::unique_ptr<ForwardedCall> call, Encoding encoding, grpc::ByteBuffer first,
                  httplib::Response& response) {
  std::string body = DataFrame(encoding, first);
  grpc::ByteBuffer extra;
  while (call->Read(&extra)) body += DataFrame(encoding, extra);  // a unary call has none; pass on what comes
  const grpc::Status status = call->Finish();
  body += TrailersFrame(encoding, *call, status);
  response.status = 200;
  response.set_content(body, ResponseType(encoding));
}

void RespondStreaming(std::unique_ptr<ForwardedCall> call, Encoding encoding, grpc::ByteBuffer first,
                      httplib::Response& response) {
  auto stream = std::make_shared<WebStream>();
  stream->encoding = encoding;
  stream->first_frame = DataFrame(encoding, first);
  stream->call = std::move(call);
  response.status = 200;
  response.set_chunked_content_provider(ResponseType(encoding), [stream](size_t, httplib::DataSink& sink) {
    if (!stream->first_frame.empty()) {
      const std::string frame = std::move(stream->first_frame);
      stream->first_frame.clear();
      return sink.write(frame.data(), frame.size());
    }
    grpc::ByteBuffer message;
    if (stream->call->Read(&message, [&sink] { return sink.is_writable(); })) {
      const std::string frame = DataFrame(stream->encoding, message);
      return sink.write(frame.data(), frame.size());
    }
    const grpc::Status status = stream->call->Finish();
    const std::string trailers = TrailersFrame(stream->encoding, *stream->call, status);
    if (!sink.write(trailers.data(), trailers.size())) return false;
    sink.done();
    return true;
  });
}

}  // namespace

bool IsGrpcWebMediaType(const std::string& media_type) {
  return media_type == "application/grpc-web" || media_type == "application/grpc-web+proto" ||
         media_type == "application/grpc-web-text" || media_type == "application/grpc-web-text+proto";
}

void HandleGrpcWeb(GatewayContext& context, const httplib::Request& request, httplib::Response& response) {
  const std::string media_type = MediaTypeOf(request);
  if (!IsGrpcWebMediaType(media_type)) {
    return RespondError(response, 415,
                        "gRPC-web calls take Content-Type application/grpc-web(+proto) or "
                        "application/grpc-web-text(+proto), not '" +
                            request.get_header_value("Content-Type") + "'");
  }
  const Encoding encoding = media_type.starts_with("application/grpc-web-text") ? Encoding::kText : Encoding::kBinary;
  const google::protobuf::MethodDescriptor* method = FindApiMethod(request.path);
  grpc::Status status = CheckCallable(request.path, method);
  std::string message;
  if (status.ok()) status = RequestMessage(encoding, request.body, context.max_body_bytes, &message);
  CallSetup setup;
  if (status.ok()) status = CallSetupFromHeaders(HeadersOf(request), std::chrono::system_clock::now(), &setup);
  if (!status.ok()) return RespondTrailersOnly(encoding, status, {}, response);
  if (!method->server_streaming() && !setup.deadline) {
    setup.deadline = std::chrono::system_clock::now() + context.unary_deadline;
  }

  auto call = std::make_unique<ForwardedCall>(context.stub, GrpcPath(*method), setup, context.calls);
  grpc::ByteBuffer first;
  if (!call->Start(ToByteBuffer(message)) || !call->Read(&first)) {
    status = call->Finish();
    SetMetadataHeaders(call->InitialMetadata(), response);
    return RespondTrailersOnly(encoding, status, call->TrailingMetadata(), response);
  }
  SetMetadataHeaders(call->InitialMetadata(), response);
  if (method->server_streaming()) return RespondStreaming(std::move(call), encoding, std::move(first), response);
  RespondUnary(std::move(call), encoding, std::move(first), response);
}

}  // namespace asbuilt::gateway
