#include "server/app/malformed_request_status.h"

#include <grpcpp/grpcpp.h>

#include <string>

namespace asbuilt::app {
namespace {

using grpc::experimental::InterceptionHookPoints;

class MalformedRequestStatus final : public grpc::experimental::Interceptor {
 public:
  explicit MalformedRequestStatus(std::string method) : method_(std::move(method)) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status status = methods->GetSendStatus();
      if (status.error_code() == grpc::StatusCode::INTERNAL && status.error_message().empty()) {
        methods->ModifySendStatus(grpc::Status(
            grpc::StatusCode::INVALID_ARGUMENT,
            "the request to " + method_ + " is not a valid protobuf message of the method's request type"));
      }
    }
    methods->Proceed();
  }

 private:
  std::string method_;
};

class Factory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(grpc::experimental::ServerRpcInfo* info) override {
    return new MalformedRequestStatus(info->method() != nullptr ? info->method() : "this method");
  }
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewMalformedRequestStatusFactory() {
  return std::make_unique<Factory>();
}

}  // namespace asbuilt::app
