// gRPC's synchronous server answers a request whose bytes do not parse as
// the method's request message with INTERNAL and no message, which reads as
// a server bug. This interceptor turns exactly that status (INTERNAL with an
// empty message: every INTERNAL our services send carries a reason) into
// INVALID_ARGUMENT naming the method, so a client with a broken encoder
// learns that the fault is in its request.
#pragma once

#include <grpcpp/support/server_interceptor.h>

#include <memory>

namespace asbuilt::app {

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewMalformedRequestStatusFactory();

}  // namespace asbuilt::app
