#include "server/gateway/forwarded_call.h"

#include <grpcpp/support/byte_buffer.h>
#include <grpcpp/support/slice.h>

namespace asbuilt::gateway {
namespace {

constexpr auto kPollInterval = std::chrono::milliseconds(200);

std::multimap<std::string, std::string> ToStringMap(
    const std::multimap<grpc::string_ref, grpc::string_ref>& metadata) {
  std::multimap<std::string, std::string> result;
  for (const auto& [key, value] : metadata) {
    result.emplace(std::string(key.data(), key.size()), std::string(value.data(), value.size()));
  }
  return result;
}

}  // namespace

void CallRegistry::Add(grpc::ClientContext* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  live_.insert(context);
  if (stopping_) context->TryCancel();
}

void CallRegistry::Remove(grpc::ClientContext* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  live_.erase(context);
}

void CallRegistry::CancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopping_ = true;
  for (grpc::ClientContext* context : live_) context->TryCancel();
}

bool CallRegistry::stopping() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopping_;
}

ForwardedCall::ForwardedCall(grpc::GenericStub& stub, std::string grpc_method, const CallSetup& setup,
                             CallRegistry& registry)
    : registry_(registry) {
  for (const auto& [key, value] : setup.metadata) context_.AddMetadata(key, value);
  if (setup.deadline) context_.set_deadline(*setup.deadline);
  stream_ = stub.PrepareCall(&context_, grpc_method, &queue_);
  registry_.Add(&context_);
}

ForwardedCall::~ForwardedCall() {
  if (started_ && !finished_) (void)Finish();
  registry_.Remove(&context_);
  stream_.reset();
  queue_.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (queue_.Next(&tag, &ok)) {
  }
}

bool ForwardedCall::Wait(void* tag, const KeepGoing& keep_going) {
  bool cancelled = false;
  while (true) {
    void* got = nullptr;
    bool ok = false;
    const auto deadline = std::chrono::system_clock::now() + kPollInterval;
    switch (queue_.AsyncNext(&got, &ok, deadline)) {
      case grpc::CompletionQueue::GOT_EVENT:
        // One operation is outstanding at a time, so this is ours.
        (void)tag;
        return ok;
      case grpc::CompletionQueue::TIMEOUT:
        if (!cancelled && (registry_.stopping() || (keep_going && !keep_going()))) {
          context_.TryCancel();
          cancelled = true;  // the operation now completes with ok = false
        }
        break;
      case grpc::CompletionQueue::SHUTDOWN:
        return false;
    }
  }
}

bool ForwardedCall::Start(const grpc::ByteBuffer& request, const KeepGoing& keep_going) {
  started_ = true;
  stream_->StartCall(this);
  if (!Wait(this, keep_going)) {
    reads_done_ = true;
    return false;
  }
  // The one request message and the half-close in a single operation.
  stream_->Write(request, grpc::WriteOptions().set_last_message(), this);
  if (!Wait(this, keep_going)) {
    reads_done_ = true;
    return false;
  }
  return true;
}

bool ForwardedCall::Read(grpc::ByteBuffer* message, const KeepGoing& keep_going) {
  if (reads_done_) return false;
  stream_->Read(message, this);
  if (!Wait(this, keep_going)) {
    reads_done_ = true;
    return false;
  }
  return true;
}

grpc::Status ForwardedCall::Finish() {
  if (finished_) return status_;
  finished_ = true;
  if (!started_) {
    status_ = grpc::Status(grpc::StatusCode::INTERNAL, "gateway: call finished before it started");
    return status_;
  }
  if (!reads_done_) context_.TryCancel();  // giving up early: stop the server side too
  stream_->Finish(&status_, this);
  // Finish always completes (ok is true); no keep_going: the call is ending.
  (void)Wait(this, {});
  return status_;
}

std::multimap<std::string, std::string> ForwardedCall::InitialMetadata() const {
  return ToStringMap(context_.GetServerInitialMetadata());
}

std::multimap<std::string, std::string> ForwardedCall::TrailingMetadata() const {
  return ToStringMap(context_.GetServerTrailingMetadata());
}

grpc::Status CallUnary(grpc::GenericStub& stub, const std::string& grpc_method, const CallSetup& setup,
                       CallRegistry& registry, const std::string& request, std::string* response) {
  ForwardedCall call(stub, grpc_method, setup, registry);
  if (!call.Start(ToByteBuffer(request))) return call.Finish();
  grpc::ByteBuffer message;
  if (!call.Read(&message)) {
    grpc::Status status = call.Finish();
    if (status.ok()) return grpc::Status(grpc::StatusCode::INTERNAL, grpc_method + ": no response message");
    return status;
  }
  *response = FromByteBuffer(message);
  grpc::ByteBuffer extra;
  const bool more = call.Read(&extra);
  grpc::Status status = call.Finish();
  if (more && status.ok()) return grpc::Status(grpc::StatusCode::INTERNAL, grpc_method + ": more than one response");
  return status;
}

grpc::ByteBuffer ToByteBuffer(const std::string& bytes) {
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

std::string FromByteBuffer(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  std::string bytes;
  if (!buffer.Dump(&slices).ok()) return bytes;
  bytes.reserve(buffer.Length());
  for (const grpc::Slice& slice : slices) {
    bytes.append(reinterpret_cast<const char*>(slice.begin()), slice.size());
  }
  return bytes;
}

}  // namespace asbuilt::gateway
