#include "clients/cli/client_connection.h"

#include <fmt/format.h>

#include "clients/cli/global_options.h"
#include "clients/cli/local_files.h"

namespace asbuilt::cli {

grpc::ChannelArguments ClientChannelArguments() {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(16 << 20);
  arguments.SetMaxSendMessageSize(16 << 20);
  return arguments;
}

ClientConnection::ClientConnection(std::shared_ptr<grpc::Channel> channel, std::string label, std::string token,
                                   std::chrono::milliseconds unary_timeout)
    : channel_(std::move(channel)),
      label_(std::move(label)),
      token_(std::move(token)),
      unary_timeout_(unary_timeout),
      datasets_(v1::DatasetService::NewStub(channel_)),
      jobs_(v1::JobService::NewStub(channel_)),
      artifacts_(v1::ArtifactService::NewStub(channel_)),
      health_(v1::HealthService::NewStub(channel_)) {}

grpc::Status ClientConnection::Open(const GlobalOptions& options, std::unique_ptr<ClientConnection>* connection) {
  if (options.server.empty()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "--server is empty (give HOST:PORT)");
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (options.tls || !options.ca_cert.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (!options.ca_cert.empty()) {
      if (grpc::Status status = ReadTextFile(options.ca_cert, &ssl.pem_root_certs); !status.ok()) return status;
    }
    credentials = grpc::SslCredentials(ssl);
  }
  auto channel = grpc::CreateCustomChannel(options.server, credentials, ClientChannelArguments());
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(options.timeout_seconds * 1000.0));
  *connection = std::make_unique<ClientConnection>(std::move(channel), options.server, options.token, timeout);
  return grpc::Status::OK;
}

void ClientConnection::PrepareStream(grpc::ClientContext* context) const {
  if (!token_.empty()) context->AddMetadata("authorization", fmt::format("Bearer {}", token_));
}

void ClientConnection::PrepareUnary(grpc::ClientContext* context) const {
  PrepareStream(context);
  if (unary_timeout_.count() > 0) context->set_deadline(std::chrono::system_clock::now() + unary_timeout_);
}

}  // namespace asbuilt::cli
