#include "server/gateway/rest_routes.h"

#include <google/protobuf/descriptor.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

#include "server/gateway/api_methods.h"

namespace asbuilt::gateway {
namespace {

struct RouteSpec {
  const char* method;
  const char* path;
  const char* grpc_method;
  RequestBody body;
  const char* raw_body_field;
  std::vector<QueryParameter> query;
  ResponseBody response;
};

const std::vector<QueryParameter> kPaging = {{"pageSize", "page_size"}, {"pageToken", "page_token"}};

std::vector<QueryParameter> With(std::vector<QueryParameter> base, std::vector<QueryParameter> more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

// One row per "REST:" comment of the protos.
std::vector<RouteSpec> Specs() {
  using B = RequestBody;
  using R = ResponseBody;
  return {
      // DatasetService (UploadDataset is client-streaming: gRPC only).
      {"POST", "/v1/uploads", "/asbuilt.v1.DatasetService/CreateUpload", B::kJson, "", {}, R::kJson},
      {"PUT", "/v1/uploads/{upload_id}", "/asbuilt.v1.DatasetService/UploadChunk", B::kRawBytes,
       "chunk.data", {{"offset", "chunk.offset"}}, R::kJson},
      {"GET", "/v1/uploads/{upload_id}", "/asbuilt.v1.DatasetService/GetUploadStatus", B::kNone, "", {},
       R::kJson},
      {"DELETE", "/v1/uploads/{upload_id}", "/asbuilt.v1.DatasetService/CancelUpload", B::kNone, "", {},
       R::kJson},
      {"GET", "/v1/datasets", "/asbuilt.v1.DatasetService/ListDatasets", B::kNone, "",
       With(kPaging, {{"kind", "kind"}, {"namePrefix", "name_prefix"}}), R::kJson},
      {"GET", "/v1/datasets/{id}", "/asbuilt.v1.DatasetService/GetDataset", B::kNone, "", {}, R::kJson},
      {"DELETE", "/v1/datasets/{id}", "/asbuilt.v1.DatasetService/DeleteDataset", B::kNone, "", {},
       R::kJson},
      {"GET", "/v1/datasets/{id}:download", "/asbuilt.v1.DatasetService/DownloadDataset", B::kNone, "",
       {{"offset", "offset"}}, R::kRawBytes},
      // JobService.
      {"POST", "/v1/jobs", "/asbuilt.v1.JobService/SubmitJob", B::kJson, "", {}, R::kJson},
      {"GET", "/v1/jobs/{id}", "/asbuilt.v1.JobService/GetJob", B::kNone, "", {}, R::kJson},
      {"GET", "/v1/jobs", "/asbuilt.v1.JobService/ListJobs", B::kNone, "",
       With(kPaging, {{"state", "state"}, {"type", "type"}}), R::kJson},
      {"POST", "/v1/jobs/{id}:cancel", "/asbuilt.v1.JobService/CancelJob", B::kJson, "", {}, R::kJson},
      {"GET", "/v1/jobs/{id}:watch", "/asbuilt.v1.JobService/WatchJob", B::kNone, "", {}, R::kNdjson},
      // ArtifactService.
      {"GET", "/v1/jobs/{job_id}/artifacts", "/asbuilt.v1.ArtifactService/ListArtifacts", B::kNone, "", {},
       R::kJson},
      {"GET", "/v1/jobs/{job_id}/artifacts/{name}", "/asbuilt.v1.ArtifactService/DownloadArtifact",
       B::kNone, "", {{"offset", "offset"}}, R::kRawBytes},
      // ViewService.
      {"GET", "/v1/datasets/{dataset_id}/view", "/asbuilt.v1.ViewService/GetViewIndex", B::kNone, "", {},
       R::kJson},
      {"POST", "/v1/datasets/{dataset_id}/view:tiles", "/asbuilt.v1.ViewService/GetViewTiles", B::kJson, "", {},
       R::kNdjson},
      // HealthService (/healthz is served beside it, from the same RPC).
      {"GET", "/v1/health", "/asbuilt.v1.HealthService/Check", B::kNone, "", {}, R::kJson},
  };
}

// A row that names no method is a programming error in this file: fail at
// once and loudly rather than serve a route that can only answer 500.
[[noreturn]] void BrokenTable(const std::string& why) {
  spdlog::critical("gateway REST table: {}", why);
  std::abort();
}

std::vector<RestRoute> BuildRoutes() {
  std::vector<RestRoute> routes;
  for (RouteSpec& spec : Specs()) {
    Result<PathTemplate> path = PathTemplate::Parse(spec.path);
    if (!path.ok()) BrokenTable(path.error().message);
    RestRoute route{spec.method, std::move(path.value()), spec.grpc_method, spec.body, spec.raw_body_field,
                    std::move(spec.query), spec.response, nullptr};
    route.descriptor = FindApiMethod(route.grpc_method);
    if (route.descriptor == nullptr) BrokenTable("no gRPC method " + route.grpc_method);
    routes.push_back(std::move(route));
  }
  return routes;
}

}  // namespace

const std::vector<RestRoute>& RestRoutes() {
  static const std::vector<RestRoute> routes = BuildRoutes();
  return routes;
}

RouteLookup FindRestRoute(std::string_view http_method, std::string_view path) {
  const std::string_view method = http_method == "HEAD" ? std::string_view("GET") : http_method;
  RouteLookup lookup;
  for (const RestRoute& route : RestRoutes()) {
    std::optional<PathBindings> bindings = route.path.Match(path);
    if (!bindings) continue;
    if (route.method == method) {
      lookup.route = &route;
      lookup.bindings = std::move(*bindings);
      lookup.allowed_methods.clear();
      return lookup;
    }
    if (lookup.allowed_methods.find(route.method) == std::string::npos) {
      if (!lookup.allowed_methods.empty()) lookup.allowed_methods += ", ";
      lookup.allowed_methods += route.method;
    }
  }
  return lookup;
}

}  // namespace asbuilt::gateway
