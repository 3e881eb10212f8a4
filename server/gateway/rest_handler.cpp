#include "server/gateway/rest_handler.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <memory>

#include "asbuilt/v1/artifacts.pb.h"
#include "asbuilt/v1/common.pb.h"
#include "server/api/status_mapping.h"
#include "server/gateway/api_methods.h"
#include "server/gateway/error_body.h"
#include "server/gateway/json_transcoding.h"

namespace asbuilt::gateway {
namespace {

constexpr const char* kJsonType = "application/json";
constexpr const char* kNdjsonType = "application/x-ndjson";
constexpr const char* kOctetStreamType = "application/octet-stream";

// A JSON body must say so; an empty body (e.g. POST :cancel) needs no type.
bool AcceptsBodyType(const RestRoute& route, const httplib::Request& request) {
  if (route.body != RequestBody::kJson || request.body.empty()) return true;
  return MediaTypeOf(request) == kJsonType;
}

grpc::Status ResponseToJson(const google::protobuf::MethodDescriptor& method, const std::string& bytes,
                            std::string* json) {
  std::unique_ptr<google::protobuf::Message> message = NewResponse(method);
  if (!message->ParseFromString(bytes)) {
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        "gateway: the service's " + message->GetDescriptor()->full_name() + " did not parse");
  }
  *json = MessageToJson(*message);
  return grpc::Status::OK;
}

void RespondUnary(GatewayContext& context, const RestRoute& route, const CallSetup& setup,
                  const std::string& request_bytes, httplib::Response& response) {
  std::string response_bytes;
  grpc::Status status = CallUnary(context.stub, route.grpc_method, setup, context.calls, request_bytes, &response_bytes);
  std::string json;
  if (status.ok()) status = ResponseToJson(*route.descriptor, response_bytes, &json);
  if (!status.ok()) return RespondError(response, status);
  response.status = 200;
  response.set_content(json, kJsonType);
}

// A started stream whose first message was read before the response was
// committed (so a failure at once still gets its proper HTTP status).
struct OpenStream {
  std::unique_ptr<ForwardedCall> call;
  grpc::ByteBuffer first;
  bool has_first = false;
};

// Starts the call and reads the first message. On failure before any
// message the response is already the error; returns nullptr then, and also
// when the stream ended OK without a message (`empty` set).
std::shared_ptr<OpenStream> OpenServerStream(GatewayContext& context, const RestRoute& route, const CallSetup& setup,
                                             const std::string& request_bytes, httplib::Response& response,
                                             bool* empty) {
  auto stream = std::make_shared<OpenStream>();
  stream->call = std::make_unique<ForwardedCall>(context.stub, route.grpc_method, setup, context.calls);
  *empty = false;
  if (stream->call->Start(ToByteBuffer(request_bytes)) && stream->call->Read(&stream->first)) {
    stream->has_first = true;
    return stream;
  }
  const grpc::Status status = stream->call->Finish();
  if (!status.ok()) {
    RespondError(response, status);
  } else {
    *empty = true;
  }
  return nullptr;
}

void RespondNdjson(GatewayContext& context, const RestRoute& route, const CallSetup& setup,
                   const std::string& request_bytes, httplib::Response& response) {
  bool empty = false;
  std::shared_ptr<OpenStream> stream = OpenServerStream(context, route, setup, request_bytes, response, &empty);
  if (!stream) {
    if (empty) {
      response.status = 200;
      response.set_content("", kNdjsonType);
    }
    return;
  }
  const google::protobuf::MethodDescriptor* method = route.descriptor;
  response.status = 200;
  response.set_chunked_content_provider(kNdjsonType, [stream, method](size_t, httplib::DataSink& sink) {
    grpc::ByteBuffer message;
    if (stream->has_first) {
      message = std::move(stream->first);
      stream->has_first = false;
    } else if (!stream->call->Read(&message, [&sink] { return sink.is_writable(); })) {
      // The stream ended: a failure after events is the last line, since the
      // HTTP status was already sent.
      const grpc::Status status = stream->call->Finish();
      if (!status.ok()) {
        const std::string line = ErrorJson(status) + "\n";
        if (!sink.write(line.data(), line.size())) return false;
      }
      sink.done();
      return true;
    }
    std::string json;
    const grpc::Status converted = ResponseToJson(*method, FromByteBuffer(message), &json);
    json = (converted.ok() ? json : ErrorJson(converted)) + "\n";
    return sink.write(json.data(), json.size());
  });
}

// The artifact's media type from ListArtifacts, or octet-stream (also when
// the listing fails: the download itself then reports why).
std::string ArtifactMediaType(GatewayContext& context, const CallSetup& setup, const std::string& job_id,
                              const std::string& name) {
  v1::ListArtifactsRequest list;
  list.set_job_id(job_id);
  std::string bytes;
  const grpc::Status status = CallUnary(context.stub, "/asbuilt.v1.ArtifactService/ListArtifacts", setup,
                                        context.calls, list.SerializeAsString(), &bytes);
  v1::ListArtifactsResponse artifacts;
  if (!status.ok() || !artifacts.ParseFromString(bytes)) return kOctetStreamType;
  for (const v1::Artifact& artifact : artifacts.artifacts()) {
    if (artifact.name() == name && !artifact.media_type().empty()) return artifact.media_type();
  }
  return kOctetStreamType;
}

// Feeds httplib's provider from DataChunks, checking that each continues
// where the last ended.
struct ChunkFeeder {
  std::shared_ptr<OpenStream> stream;
  std::string pending;       // bytes received, not yet written
  uint64_t next_offset = 0;  // absolute offset of the next byte the stream must deliver

  // Makes `pending` non-empty; false when the stream ended or broke.
  bool Fill(const httplib::DataSink& sink) {
    while (pending.empty()) {
      grpc::ByteBuffer buffer;
      if (stream->has_first) {
        buffer = std::move(stream->first);
        stream->has_first = false;
      } else if (!stream->call->Read(&buffer, [&sink] { return sink.is_writable(); })) {
        return false;
      }
      v1::DataChunk chunk;
      if (!chunk.ParseFromString(FromByteBuffer(buffer)) || chunk.offset() != next_offset) return false;
      next_offset += chunk.data().size();
      pending = std::move(*chunk.mutable_data());
    }
    return true;
  }
};

void RespondRawBytes(GatewayContext& context, const RestRoute& route, const CallSetup& setup,
                     const google::protobuf::Message& request, httplib::Response& response) {
  // Both download requests carry the start offset in field "offset".
  const google::protobuf::FieldDescriptor* offset_field = request.GetDescriptor()->FindFieldByName("offset");
  const uint64_t start = offset_field ? request.GetReflection()->GetUInt64(request, offset_field) : 0;
  std::string media_type = kOctetStreamType;
  if (const auto* artifact = dynamic_cast<const v1::DownloadArtifactRequest*>(&request)) {
    CallSetup list_setup = setup;
    if (!list_setup.deadline) list_setup.deadline = std::chrono::system_clock::now() + context.unary_deadline;
    media_type = ArtifactMediaType(context, list_setup, artifact->job_id(), artifact->name());
    response.set_header("Content-Disposition", "attachment; filename=\"" + artifact->name() + "\"");
  }
  bool empty = false;
  std::shared_ptr<OpenStream> stream =
      OpenServerStream(context, route, setup, request.SerializeAsString(), response, &empty);
  if (!stream) {
    if (empty) {
      response.status = 200;
      response.set_content("", media_type);
    }
    return;
  }
  v1::DataChunk first;
  if (!first.ParseFromString(FromByteBuffer(stream->first))) {
    return RespondError(response, grpc::Status(grpc::StatusCode::INTERNAL, "gateway: a DataChunk did not parse"));
  }
  auto feeder = std::make_shared<ChunkFeeder>();
  feeder->stream = stream;
  feeder->next_offset = start;
  response.status = 200;
  if (first.total_size() > start) {
    const uint64_t length = first.total_size() - start;
    response.set_content_provider(length, media_type, [feeder](size_t offset, size_t length, httplib::DataSink& sink) {
      // httplib asks for the bytes from `offset` on; they must be the next
      // ones the stream delivers (ranges are not applied to API downloads).
      (void)offset;
      if (!feeder->Fill(sink)) return false;  // ended early or broke: the client sees a short body
      const size_t count = std::min(length, feeder->pending.size());
      const bool written = sink.write(feeder->pending.data(), count);
      feeder->pending.erase(0, count);
      return written;
    });
    return;
  }
  // Size unknown: chunked, until the stream ends.
  response.set_chunked_content_provider(media_type, [feeder](size_t, httplib::DataSink& sink) {
    if (!feeder->Fill(sink)) {
      const grpc::Status status = feeder->stream->call->Finish();
      if (!status.ok()) return false;  // the client sees a broken chunked body, not a silent short file
      sink.done();
      return true;
    }
    const bool written = sink.write(feeder->pending.data(), feeder->pending.size());
    feeder->pending.clear();
    return written;
  });
}

}  // namespace

void HandleRest(GatewayContext& context, const RestRoute& route, const PathBindings& bindings,
                const httplib::Request& request, httplib::Response& response) {
  if (!AcceptsBodyType(route, request)) {
    return RespondError(response, 415,
                        route.Label() + " takes a JSON body (Content-Type: application/json), not '" +
                            request.get_header_value("Content-Type") + "'");
  }
  std::unique_ptr<google::protobuf::Message> message = NewRequest(*route.descriptor);
  grpc::Status status = BuildRestRequest(route, bindings, request.params, request.body, message.get());
  if (!status.ok()) return RespondError(response, status);
  CallSetup setup;
  status = CallSetupFromHeaders(HeadersOf(request), std::chrono::system_clock::now(), &setup);
  if (!status.ok()) return RespondError(response, status);
  switch (route.response) {
    case ResponseBody::kJson:
      if (!setup.deadline) setup.deadline = std::chrono::system_clock::now() + context.unary_deadline;
      return RespondUnary(context, route, setup, message->SerializeAsString(), response);
    case ResponseBody::kNdjson:
      return RespondNdjson(context, route, setup, message->SerializeAsString(), response);
    case ResponseBody::kRawBytes:
      return RespondRawBytes(context, route, setup, *message, response);
  }
}

}  // namespace asbuilt::gateway
