// The unary JobService calls with the connection's token and deadline.
#pragma once

#include <grpcpp/support/status.h>

#include <string>

#include "asbuilt/v1/jobs.pb.h"

namespace asbuilt::cli {

class ClientConnection;

grpc::Status SubmitJob(ClientConnection& connection, const v1::SubmitJobRequest& request, v1::Job* job);
grpc::Status GetJob(ClientConnection& connection, const std::string& id, v1::Job* job);
grpc::Status CancelJob(ClientConnection& connection, const std::string& id, v1::Job* job);

}  // namespace asbuilt::cli
