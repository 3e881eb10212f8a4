#include "server/gateway/api_methods.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <string>

#include "asbuilt/v1/artifacts.pb.h"
#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/health.pb.h"
#include "asbuilt/v1/jobs.pb.h"
#include "asbuilt/v1/views.pb.h"

namespace asbuilt::gateway {
namespace {

constexpr std::string_view kApiPackage = "asbuilt.v1";

// The generated pool only knows a .proto file once its .pb.cc object is
// linked; the gateway refers to no message of some files by name, so touch
// one message of each to make sure the static library brings them in.
void EnsureApiFilesLinked() {
  static const bool linked = [] {
    (void)v1::DataChunk::descriptor();
    (void)v1::CreateUploadRequest::descriptor();
    (void)v1::SubmitJobRequest::descriptor();
    (void)v1::ListArtifactsRequest::descriptor();
    (void)v1::HealthCheckRequest::descriptor();
    (void)v1::GetViewIndexRequest::descriptor();
    return true;
  }();
  (void)linked;
}

std::unique_ptr<google::protobuf::Message> NewMessage(const google::protobuf::Descriptor* type) {
  const google::protobuf::Message* prototype =
      google::protobuf::MessageFactory::generated_factory()->GetPrototype(type);
  return std::unique_ptr<google::protobuf::Message>(prototype->New());
}

}  // namespace

const google::protobuf::MethodDescriptor* FindApiMethod(std::string_view grpc_path) {
  EnsureApiFilesLinked();
  // "/<package>.<Service>/<Method>": exactly two slashes, both parts non-empty.
  if (grpc_path.size() < 4 || grpc_path.front() != '/') return nullptr;
  const std::string_view rest = grpc_path.substr(1);
  const size_t slash = rest.find('/');
  if (slash == std::string_view::npos || slash == 0 || slash + 1 == rest.size()) return nullptr;
  const std::string_view service_name = rest.substr(0, slash);
  const std::string_view method_name = rest.substr(slash + 1);
  if (method_name.find('/') != std::string_view::npos) return nullptr;
  if (service_name.size() <= kApiPackage.size() + 1 || !service_name.starts_with(kApiPackage) ||
      service_name[kApiPackage.size()] != '.') {
    return nullptr;
  }
  const google::protobuf::ServiceDescriptor* service =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(std::string(service_name));
  if (service == nullptr) return nullptr;
  return service->FindMethodByName(std::string(method_name));
}

std::string GrpcPath(const google::protobuf::MethodDescriptor& method) {
  return "/" + method.service()->full_name() + "/" + method.name();
}

std::unique_ptr<google::protobuf::Message> NewRequest(const google::protobuf::MethodDescriptor& method) {
  return NewMessage(method.input_type());
}

std::unique_ptr<google::protobuf::Message> NewResponse(const google::protobuf::MethodDescriptor& method) {
  return NewMessage(method.output_type());
}

}  // namespace asbuilt::gateway
