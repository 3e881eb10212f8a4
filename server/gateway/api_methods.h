// The gRPC methods the gateway may forward to: those of the asbuilt.v1
// services, found in protobuf's generated descriptor pool by their full
// path "/asbuilt.v1.JobService/GetJob". Anything else (reflection, other
// packages) is not reachable through the gateway.
#pragma once

#include <memory>
#include <string_view>

namespace google::protobuf {
class Message;
class MethodDescriptor;
}  // namespace google::protobuf

namespace asbuilt::gateway {

// nullptr for an unknown method or one outside package asbuilt.v1.
const google::protobuf::MethodDescriptor* FindApiMethod(std::string_view grpc_path);

// "/asbuilt.v1.JobService/GetJob" of a method descriptor.
std::string GrpcPath(const google::protobuf::MethodDescriptor& method);

// A new, empty message of the method's request / response type.
std::unique_ptr<google::protobuf::Message> NewRequest(const google::protobuf::MethodDescriptor& method);
std::unique_ptr<google::protobuf::Message> NewResponse(const google::protobuf::MethodDescriptor& method);

}  // namespace asbuilt::gateway
