// One call forwarded to the gRPC services over the gateway's channel, with
// raw ByteBuffers (grpc::GenericStub), driven synchronously on its own
// completion queue. Every RPC kind the gateway forwards is "one request
// message, then zero or more responses": a unary call is just the case of
// exactly one response, so REST and gRPC-web share this one class.
//
// Waiting never blocks forever without a look around: every 200 ms it asks
// `keep_going` (client still there?) and the registry (gateway stopping?),
// and cancels the call when either says stop.
#pragma once

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace asbuilt::gateway {

// The live calls, so Stop() can cancel streams that would otherwise hold
// their HTTP threads until the job they watch finishes.
class CallRegistry {
 public:
  void Add(grpc::ClientContext* context);
  void Remove(grpc::ClientContext* context);
  // Cancels every live call; calls started afterwards are cancelled at once.
  void CancelAll();
  bool stopping() const;

 private:
  mutable std::mutex mutex_;
  std::set<grpc::ClientContext*> live_;
  bool stopping_ = false;
};

struct CallSetup {
  std::vector<std::pair<std::string, std::string>> metadata;  // lower-case keys
  std::optional<std::chrono::system_clock::time_point> deadline;
};

class ForwardedCall {
 public:
  ForwardedCall(grpc::GenericStub& stub, std::string grpc_method, const CallSetup& setup,
                CallRegistry& registry);
  ~ForwardedCall();
  ForwardedCall(const ForwardedCall&) = delete;
  ForwardedCall& operator=(const ForwardedCall&) = delete;

  using KeepGoing = std::function<bool()>;

  // Starts the call, sends `request` as its only message and half-closes.
  // false when the call already failed (then Finish() says why).
  bool Start(const grpc::ByteBuffer& request, const KeepGoing& keep_going = {});
  // The next response message; false at the end of the stream or on a
  // failure (then Finish() says which).
  bool Read(grpc::ByteBuffer* message, const KeepGoing& keep_going = {});
  // The call's status; call once, after Read returned false or to give up
  // early (it cancels a call still running).
  grpc::Status Finish();

  // Valid once the first Read returned (or after Finish).
  std::multimap<std::string, std::string> InitialMetadata() const;
  // Valid after Finish.
  std::multimap<std::string, std::string> TrailingMetadata() const;

 private:
  bool Wait(void* tag, const KeepGoing& keep_going);

  CallRegistry& registry_;
  grpc::ClientContext context_;
  grpc::CompletionQueue queue_;
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> stream_;
  bool started_ = false;
  bool reads_done_ = false;
  bool finished_ = false;
  grpc::Status status_;
};

// One unary call to completion: serialized request in, serialized response
// out (the common case of /healthz and the artifact media-type lookup).
grpc::Status CallUnary(grpc::GenericStub& stub, const std::string& grpc_method, const CallSetup& setup,
                       CallRegistry& registry, const std::string& request, std::string* response);

// ByteBuffer <-> bytes.
grpc::ByteBuffer ToByteBuffer(const std::string& bytes);
std::string FromByteBuffer(const grpc::ByteBuffer& buffer);

}  // namespace asbuilt::gateway
