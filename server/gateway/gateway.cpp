#include "server/gateway/gateway.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <grpcpp/grpcpp.h>

#include <fstream>
#include <mutex>
#include <system_error>
#include <thread>

#include "asbuilt/v1/health.pb.h"
#include "server/gateway/api_methods.h"
#include "server/gateway/bounded_task_queue.h"
#include "server/gateway/gateway_context.h"
#include "server/gateway/grpc_web_handler.h"
#include "server/gateway/rest_handler.h"
#include "server/gateway/rest_routes.h"

namespace asbuilt::gateway {
namespace {

constexpr auto kHealthDeadline = std::chrono::seconds(5);
constexpr auto kStartTimeout = std::chrono::seconds(10);
constexpr size_t kStaticReadBytes = 64 * 1024;

// What the logger needs of the request the pre-routing handler saw on this
// thread (httplib runs a request's routing, writing and logging on one
// thread, one request at a time).
struct RequestTrace {
  bool in_flight = false;
  bool counted = false;
  std::string route;
};
thread_local RequestTrace tl_trace;

bool IsGetLike(const std::string& method) { return method == "GET" || method == "HEAD"; }

bool IsRestPath(const std::string& path) { return path == "/v1" || path.starts_with("/v1/"); }

bool LooksLikeGrpcWeb(const httplib::Request& request) {
  return request.path.starts_with("/asbuilt.") || IsGrpcWebMediaType(MediaTypeOf(request));
}

std::string_view DefaultMessage(int status) {
  switch (status) {
    case 400: return "bad request";
    case 404: return "not found";
    case 408: return "request timeout";
    case 413: return "request body too large";
    case 414: return "request URI too long";
    case 416: return "range not satisfiable";
    default: return status >= 500 ? "internal error" : "request failed";
  }
}

size_t HeaderBytes(const httplib::Request& request) {
  size_t bytes = 0;
  for (const auto& [key, value] : request.headers) bytes += key.size() + value.size() + 4;  // ": " and CRLF
  return bytes;
}

Status ValidateOptions(const GatewayOptions& options) {
  if (!options.channel) return MakeError(ErrorCode::kInvalidArgument, "gateway: no gRPC channel to forward to");
  if (options.port < 0 || options.port > 65535) {
    return MakeError(ErrorCode::kInvalidArgument, "gateway: port " + std::to_string(options.port) + " is out of range");
  }
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "gateway: TLS needs both a certificate and a key file");
  }
  if (options.threads < 1 || options.max_queued_connections < 1 || options.keep_alive_max_requests < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "gateway: threads, queued connections and keep-alive requests must be >= 1");
  }
  if (options.max_body_bytes == 0 || options.max_header_bytes == 0) {
    return MakeError(ErrorCode::kInvalidArgument, "gateway: body and header limits must be > 0");
  }
  if (!options.static_dir.empty()) {
    std::error_code error;
    if (!std::filesystem::is_directory(options.static_dir, error)) {
      return MakeError(ErrorCode::kNotFound,
                       "gateway: static folder " + options.static_dir.string() + " is not a folder");
    }
  }
  return Status::Ok();
}

}  // namespace

struct Gateway::Impl {
  Impl(GatewayOptions opts) : options(std::move(opts)), context(options.channel, options.cors_origins) {
    context.max_body_bytes = options.max_body_bytes;
    context.unary_deadline = options.unary_deadline;
    context.metrics_text = options.metrics;
    if (!options.static_dir.empty()) context.static_files.emplace(options.static_dir);
  }

  GatewayOptions options;
  GatewayContext context;
  std::unique_ptr<httplib::Server> server;
  std::thread listener;
  int port = 0;
  std::mutex queue_mutex;
  BoundedTaskQueue* queue = nullptr;  // owned by httplib while its listen loop runs
  std::once_flag stopped;

  Status Configure();
  Status Bind();
  Status Run();
  void Stop();

  httplib::Server::HandlerResponse PreRoute(const httplib::Request& request, httplib::Response& response);
  void PostRoute(const httplib::Response& response);
  void Log(const httplib::Request& request, const httplib::Response& response);
  void Dispatch(const httplib::Request& request, httplib::Response& response);
  void HandleOptions(const httplib::Request& request, httplib::Response& response);
  void HandleHealthz(httplib::Response& response);
  void HandleMetrics(httplib::Response& response);
  void HandleStatic(const httplib::Request& request, httplib::Response& response);
  std::string RouteLabel(const httplib::Request& request) const;
  void AddCorsHeaders(const httplib::Request& request, httplib::Response& response) const;
};

Status Gateway::Impl::Configure() {
  if (!options.tls_cert.empty()) {
    auto tls = std::make_unique<httplib::SSLServer>(options.tls_cert.c_str(), options.tls_key.c_str());
    if (!tls->is_valid()) {
      return MakeError(ErrorCode::kInvalidArgument, "gateway: TLS certificate " + options.tls_cert + " or key " +
                                                        options.tls_key + " could not be loaded");
    }
    server = std::move(tls);
  } else {
    server = std::make_unique<httplib::Server>();
  }
  httplib::Server& http = *server;
  http.set_payload_max_length(options.max_body_bytes);
  http.set_read_timeout(options.read_timeout);
  http.set_write_timeout(options.write_timeout);
  http.set_keep_alive_timeout(options.keep_alive_timeout.count());
  http.set_keep_alive_max_count(static_cast<size_t>(options.keep_alive_max_requests));
  // httplib's default also sets SO_REUSEPORT, which lets a second process
  // bind the same port and silently take half the connections; keep only
  // SO_REUSEADDR (a restart need not wait for TIME_WAIT).
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  http.set_tcp_nodelay(true);  // stream events and small JSON answers go out at once
  http.set_default_headers({{"X-Content-Type-Options", "nosniff"}});
  http.new_task_queue = [this]() -> httplib::TaskQueue* {
    auto* queue_ptr = new BoundedTaskQueue(static_cast<size_t>(options.threads),
                                           static_cast<size_t>(options.max_queued_connections));
    std::lock_guard<std::mutex> lock(queue_mutex);
    queue = queue_ptr;
    return queue_ptr;
  };
  http.set_pre_routing_handler([this](const httplib::Request& request, httplib::Response& response) {
    return PreRoute(request, response);
  });
  http.set_post_routing_handler([this](const httplib::Request&, httplib::Response& response) { PostRoute(response); });
  http.set_logger([this](const httplib::Request& request, const httplib::Response& response) { Log(request, response); });
  http.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const httplib::Request& request, httplib::Response& response) {
    if (!response.body.empty() || response.content_provider_) return httplib::Server::HandlerResponse::Unhandled;
    std::string message(DefaultMessage(response.status));
    if (response.status == 413) message += " (limit " + std::to_string(options.max_body_bytes) + " bytes)";
    RespondError(response, response.status, message);
    AddCorsHeaders(request, response);
    return httplib::Server::HandlerResponse::Handled;
  }));
  http.set_exception_handler([](const httplib::Request& request, httplib::Response& response, std::exception_ptr error) {
    std::string what = "unknown exception";
    try {
      if (error) std::rethrow_exception(error);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("gateway: {} {}: {}", request.method, request.path, what);
    RespondError(response, 500, "gateway: internal error");
  });
  const auto dispatch = [this](const httplib::Request& request, httplib::Response& response) {
    Dispatch(request, response);
  };
  // Every method and path reaches Dispatch, which routes itself (so it can
  // tell an unknown path, 404, from a wrong method, 405).
  http.Get(".*", dispatch);
  http.Post(".*", dispatch);
  http.Put(".*", dispatch);
  http.Patch(".*", dispatch);
  http.Delete(".*", dispatch);
  http.Options(".*", dispatch);
  return Status::Ok();
}

Status Gateway::Impl::Bind() {
  const std::string address = options.host + ":" + std::to_string(options.port);
  if (options.port == 0) {
    port = server->bind_to_any_port(options.host);
    if (port <= 0) port = 0;
  } else if (server->bind_to_port(options.host, options.port)) {
    port = options.port;
  }
  if (port == 0) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     "gateway: cannot listen on " + address + " (address in use, or not an address of this machine)");
  }
  return Status::Ok();
}

Status Gateway::Impl::Run() {
  listener = std::thread([this] {
    if (!server->listen_after_bind()) spdlog::error("gateway: the listen loop on port {} ended with an error", port);
    std::lock_guard<std::mutex> lock(queue_mutex);
    queue = nullptr;
  });
  const auto give_up = std::chrono::steady_clock::now() + kStartTimeout;
  while (!server->is_running()) {
    if (std::chrono::steady_clock::now() > give_up) {
      return MakeError(ErrorCode::kInternal, "gateway: the listen loop did not start");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return Status::Ok();
}

void Gateway::Impl::Stop() {
  std::call_once(stopped, [this] {
    context.calls.CancelAll();
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      if (queue != nullptr) queue->StopWaiting();
    }
    if (server) server->stop();
    if (listener.joinable()) listener.join();
  });
}

httplib::Server::HandlerResponse Gateway::Impl::PreRoute(const httplib::Request& request, httplib::Response& response) {
  if (!tl_trace.in_flight) context.metrics.RequestStarted();
  tl_trace.in_flight = true;
  tl_trace.counted = false;
  tl_trace.route = RouteLabel(request);
  // Byte ranges are for static files only: on an API response httplib would
  // cut the JSON. Downloads resume with ?offset=N. (The request object is
  // httplib's own, not const; it hands handlers a const view.)
  if (tl_trace.route != "static") const_cast<httplib::Request&>(request).ranges.clear();
  if (HeaderBytes(request) > options.max_header_bytes) {
    RespondError(response, 431,
                 "request headers exceed the limit of " + std::to_string(options.max_header_bytes) + " bytes");
    return httplib::Server::HandlerResponse::Handled;
  }
  return httplib::Server::HandlerResponse::Unhandled;
}

// Runs once the status is final, just before the response is written: the
// request is counted now, so a client that has its answer always finds it
// in /metrics. An answer already in memory is no longer in flight; a
// streamed one is until its last byte (Log).
void Gateway::Impl::PostRoute(const httplib::Response& response) {
  context.metrics.Count(tl_trace.in_flight ? tl_trace.route : std::string("unmatched"), response.status);
  tl_trace.counted = true;
  if (tl_trace.in_flight && !response.content_provider_) {
    context.metrics.RequestFinished();
    tl_trace.in_flight = false;
  }
}

void Gateway::Impl::Log(const httplib::Request& request, const httplib::Response& response) {
  if (!tl_trace.counted) context.metrics.Count("unmatched", response.status);
  tl_trace.counted = false;
  if (tl_trace.in_flight) context.metrics.RequestFinished();
  tl_trace.in_flight = false;
  spdlog::debug("gateway: {} {} -> {}", request.method, request.path, response.status);
}

std::string Gateway::Impl::RouteLabel(const httplib::Request& request) const {
  if (request.method == "OPTIONS") return "OPTIONS";
  if (IsRestPath(request.path)) {
    const RouteLookup lookup = FindRestRoute(request.method, request.path);
    return lookup.route ? lookup.route->Label() : "unmatched";
  }
  if (const auto* method = FindApiMethod(request.path)) return "POST " + GrpcPath(*method);
  if (request.path == "/healthz" || request.path == "/metrics") return "GET " + request.path;
  if (context.static_files && IsGetLike(request.method)) return "static";
  return "unmatched";
}

void Gateway::Impl::AddCorsHeaders(const httplib::Request& request, httplib::Response& response) const {
  if (response.has_header("Access-Control-Allow-Origin")) return;
  for (const auto& [key, value] : context.cors.ForRequest(request.get_header_value("Origin")).headers) {
    response.set_header(key, value);
  }
}

void Gateway::Impl::Dispatch(const httplib::Request& request, httplib::Response& response) {
  if (request.method == "OPTIONS") return HandleOptions(request, response);
  AddCorsHeaders(request, response);
  const std::string& path = request.path;
  if (IsRestPath(path)) {
    const RouteLookup lookup = FindRestRoute(request.method, path);
    if (lookup.route) return HandleRest(context, *lookup.route, lookup.bindings, request, response);
    if (!lookup.allowed_methods.empty()) {
      response.set_header("Allow", lookup.allowed_methods);
      return RespondError(response, 405, request.method + " is not allowed on " + path + " (allowed: " +
                                             lookup.allowed_methods + ")");
    }
    return RespondError(response, 404, "no REST route " + request.method + " " + path + " (see docs/gateway.md)");
  }
  if (LooksLikeGrpcWeb(request)) {
    if (request.method != "POST") {
      response.set_header("Allow", "POST");
      return RespondError(response, 405, "gRPC-web calls are POST, not " + request.method);
    }
    return HandleGrpcWeb(context, request, response);
  }
  if (path == "/healthz" || path == "/metrics") {
    if (!IsGetLike(request.method)) {
      response.set_header("Allow", "GET, HEAD");
      return RespondError(response, 405, path + " takes GET, not " + request.method);
    }
    return path == "/healthz" ? HandleHealthz(response) : HandleMetrics(response);
  }
  if (context.static_files && IsGetLike(request.method)) return HandleStatic(request, response);
  RespondError(response, 404, "nothing at " + request.method + " " + path);
}

void Gateway::Impl::HandleOptions(const httplib::Request& request, httplib::Response& response) {
  const std::string origin = request.get_header_value("Origin");
  if (!origin.empty() && request.has_header("Access-Control-Request-Method")) {
    const CorsHeaders cors = context.cors.ForPreflight(origin);
    if (cors.headers.empty()) return RespondError(response, 403, "origin " + origin + " is not allowed (--cors-origin)");
    for (const auto& [key, value] : cors.headers) response.set_header(key, value);
    response.status = 204;
    return;
  }
  response.set_header("Allow", "GET, HEAD, POST, PUT, DELETE, OPTIONS");
  response.status = 204;
}

void Gateway::Impl::HandleHealthz(httplib::Response& response) {
  CallSetup setup;
  setup.deadline = std::chrono::system_clock::now() + kHealthDeadline;
  std::string bytes;
  const grpc::Status status = CallUnary(context.stub, "/asbuilt.v1.HealthService/Check", setup, context.calls,
                                        v1::HealthCheckRequest().SerializeAsString(), &bytes);
  v1::HealthCheckResponse health;
  if (status.ok() && health.ParseFromString(bytes) && health.status() == v1::SERVING_STATUS_SERVING) {
    response.status = 200;
    response.set_content("ok\n", "text/plain");
    return;
  }
  response.status = 503;
  response.set_content(status.ok() ? "not serving\n" : "unavailable: " + status.error_message() + "\n", "text/plain");
}

void Gateway::Impl::HandleMetrics(httplib::Response& response) {
  std::string text = context.metrics_text ? context.metrics_text() : std::string();
  if (!text.empty() && text.back() != '\n') text.push_back('\n');
  text += context.metrics.Text();
  response.status = 200;
  response.set_content(text, "text/plain; version=0.0.4; charset=utf-8");
}

void Gateway::Impl::HandleStatic(const httplib::Request& request, httplib::Response& response) {
  const std::optional<std::filesystem::path> file = context.static_files->Resolve(request.path);
  std::error_code error;
  const uintmax_t size = file ? std::filesystem::file_size(*file, error) : 0;
  auto stream = file && !error ? std::make_shared<std::ifstream>(*file, std::ios::binary) : nullptr;
  if (!stream || !*stream) return RespondError(response, 404, "nothing at " + request.path);
  const std::string type(MediaTypeForFile(*file));
  response.set_header("Cache-Control", "no-cache");
  if (size == 0) return response.set_content("", type);
  // No status: httplib answers 200, or 206 with the ranges asked for, which
  // the provider serves by seeking.
  response.set_content_provider(size, type, [stream](size_t offset, size_t length, httplib::DataSink& sink) {
    char buffer[kStaticReadBytes];
    stream->clear();
    stream->seekg(static_cast<std::streamoff>(offset));
    stream->read(buffer, static_cast<std::streamsize>(std::min(length, kStaticReadBytes)));
    const std::streamsize got = stream->gcount();
    return got > 0 && sink.write(buffer, static_cast<size_t>(got));
  });
}

Gateway::Gateway(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Gateway::~Gateway() { Stop(); }

Result<std::unique_ptr<Gateway>> Gateway::Start(GatewayOptions options) {
  Status valid = ValidateOptions(options);
  if (!valid.ok()) return valid.error();
  (void)RestRoutes();  // build the table now, not on the first request
  auto impl = std::make_unique<Impl>(std::move(options));
  Status step = impl->Configure();
  if (step.ok()) step = impl->Bind();
  if (step.ok()) step = impl->Run();
  if (!step.ok()) {
    impl->Stop();
    return step.error();
  }
  spdlog::debug("gateway: serving {}://{}:{}", impl->options.tls_cert.empty() ? "http" : "https", impl->options.host,
               impl->port);
  return std::unique_ptr<Gateway>(new Gateway(std::move(impl)));
}

int Gateway::port() const { return impl_->port; }
const std::string& Gateway::host() const { return impl_->options.host; }
bool Gateway::tls() const { return !impl_->options.tls_cert.empty(); }

void Gateway::Stop() {
  if (impl_) impl_->Stop();
}

}  // namespace asbuilt::gateway
