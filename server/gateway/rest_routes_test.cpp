#include "server/gateway/rest_routes.h"

#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <set>

#include "server/gateway/api_methods.h"

namespace asbuilt::gateway {
namespace {

// The table must cover the API: every RPC of every asbuilt.v1 service has a
// row, except client-streaming ones (gRPC only, by the protos' comments).
TEST(RestRoutes, EveryRpcButClientStreamingHasExactlyOneRoute) {
  (void)FindApiMethod("/asbuilt.v1.HealthService/Check");  // links the generated descriptors
  std::multiset<std::string> routed;
  for (const RestRoute& route : RestRoutes()) routed.insert(route.grpc_method);
  int rpcs = 0;
  for (const char* service_name : {"asbuilt.v1.DatasetService", "asbuilt.v1.JobService",
                                   "asbuilt.v1.ArtifactService", "asbuilt.v1.HealthService",
                                   "asbuilt.v1.ViewService"}) {
    const google::protobuf::ServiceDescriptor* service =
        google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(service_name);
    ASSERT_NE(service, nullptr) << service_name;
    for (int i = 0; i < service->method_count(); ++i) {
      const google::protobuf::MethodDescriptor* method = service->method(i);
      ++rpcs;
      const size_t rows = routed.count(GrpcPath(*method));
      if (method->client_streaming()) {
        EXPECT_EQ(rows, 0u) << GrpcPath(*method);
      } else {
        EXPECT_EQ(rows, 1u) << GrpcPath(*method);
      }
    }
  }
  EXPECT_EQ(rpcs, 19);  // 9 dataset + 5 job + 2 artifact + 1 health + 2 view
  EXPECT_EQ(RestRoutes().size(), 18u);
}

TEST(RestRoutes, StreamingKindsMatchTheMethods) {
  for (const RestRoute& route : RestRoutes()) {
    EXPECT_EQ(route.descriptor->server_streaming(), route.response != ResponseBody::kJson) << route.Label();
    if (route.response == ResponseBody::kRawBytes) {
      EXPECT_EQ(route.descriptor->output_type()->full_name(), "asbuilt.v1.DataChunk") << route.Label();
    }
  }
}

TEST(RestRoutes, LookupFindsRouteAndBindings) {
  const RouteLookup cancel = FindRestRoute("POST", "/v1/jobs/job_1:cancel");
  ASSERT_NE(cancel.route, nullptr);
  EXPECT_EQ(cancel.route->grpc_method, "/asbuilt.v1.JobService/CancelJob");
  ASSERT_EQ(cancel.bindings.size(), 1u);
  EXPECT_EQ(cancel.bindings[0].second, "job_1");

  const RouteLookup download = FindRestRoute("HEAD", "/v1/jobs/j/artifacts/report.json");
  ASSERT_NE(download.route, nullptr);
  EXPECT_EQ(download.route->grpc_method, "/asbuilt.v1.ArtifactService/DownloadArtifact");

  const RouteLookup chunk = FindRestRoute("PUT", "/v1/uploads/up_1");
  ASSERT_NE(chunk.route, nullptr);
  EXPECT_EQ(chunk.route->body, RequestBody::kRawBytes);
  EXPECT_EQ(chunk.route->raw_body_field, "chunk.data");
}

TEST(RestRoutes, WrongMethodListsTheAllowedOnesAndUnknownPathNone) {
  const RouteLookup wrong = FindRestRoute("PATCH", "/v1/uploads/up_1");
  EXPECT_EQ(wrong.route, nullptr);
  EXPECT_EQ(wrong.allowed_methods, "PUT, GET, DELETE");
  const RouteLookup cancel_by_get = FindRestRoute("GET", "/v1/jobs/j:cancel");
  EXPECT_EQ(cancel_by_get.route, nullptr);
  EXPECT_EQ(cancel_by_get.allowed_methods, "POST");
  const RouteLookup unknown = FindRestRoute("GET", "/v1/nothing");
  EXPECT_EQ(unknown.route, nullptr);
  EXPECT_TRUE(unknown.allowed_methods.empty());
}

TEST(ApiMethods, OnlyAsbuiltV1MethodsAreFound) {
  ASSERT_NE(FindApiMethod("/asbuilt.v1.HealthService/Check"), nullptr);
  EXPECT_EQ(FindApiMethod("/asbuilt.v1.HealthService/Nope"), nullptr);
  EXPECT_EQ(FindApiMethod("/grpc.health.v1.Health/Check"), nullptr);
  EXPECT_EQ(FindApiMethod("/google.protobuf.Empty/x"), nullptr);
  EXPECT_EQ(FindApiMethod("/asbuilt.v1.HealthService/Check/extra"), nullptr);
  EXPECT_EQ(FindApiMethod("asbuilt.v1.HealthService/Check"), nullptr);
  EXPECT_EQ(FindApiMethod("/asbuilt.v1/Check"), nullptr);
  EXPECT_EQ(FindApiMethod(""), nullptr);
}

}  // namespace
}  // namespace asbuilt::gateway
