#include "clients/cli/job_calls.h"

#include "clients/cli/client_connection.h"

namespace asbuilt::cli {

grpc::Status SubmitJob(ClientConnection& connection, const v1::SubmitJobRequest& request, v1::Job* job) {
  grpc::ClientContext context;
  connection.PrepareUnary(&context);
  return connection.jobs().SubmitJob(&context, request, job);
}

grpc::Status GetJob(ClientConnection& connection, const std::string& id, v1::Job* job) {
  grpc::ClientContext context;
  connection.PrepareUnary(&context);
  v1::GetJobRequest request;
  request.set_id(id);
  return connection.jobs().GetJob(&context, request, job);
}

grpc::Status CancelJob(ClientConnection& connection, const std::string& id, v1::Job* job) {
  grpc::ClientContext context;
  connection.PrepareUnary(&context);
  v1::CancelJobRequest request;
  request.set_id(id);
  return connection.jobs().CancelJob(&context, request, job);
}

}  // namespace asbuilt::cli
