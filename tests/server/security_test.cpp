// Security as a user meets it on the real asbuiltd: API tokens are required
// once the server listens beyond loopback (health excepted), `asbuiltd
// tokens add` works while the server runs, and with a certificate both gRPC
// and the HTTP gateway speak TLS only.
#include "tests/server/running_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <cstdlib>

#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

grpc::StatusCode ListDatasetsCode(RunningServer& server, const std::string& token = "") {
  auto context = CallContext();
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
  v1::ListDatasetsResponse response;
  return server.datasets->ListDatasets(context.get(), v1::ListDatasetsRequest(), &response).error_code();
}

TEST(Security, BeyondLoopbackEveryCallButHealthNeedsAToken) {
  TempDir dir;
  RunningServer server(dir.File("data"), dir.File("asbuiltd.log"));
  server.set_listen_host("0.0.0.0");
  ASSERT_TRUE(server.Start());
  EXPECT_NE(server.Stderr().find("API tokens required"), std::string::npos) << server.Stderr();
  v1::HealthCheckResponse health;
  auto health_context = CallContext();
  EXPECT_TRUE(server.health->Check(health_context.get(), v1::HealthCheckRequest(), &health).ok());
  EXPECT_EQ(ListDatasetsCode(server), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ListDatasetsCode(server, "abt_not_a_real_token_000000000000000000000000"), grpc::StatusCode::UNAUTHENTICATED);

  // A token made while the server runs works at once.
  DaemonProcess add(ASBUILTD_PATH, {"tokens", "add", "ci robot", "--data-dir", dir.File("data")}, dir.File("add.log"));
  const std::optional<std::string> secret = add.ReadLine(kServerStartTimeout);
  ASSERT_EQ(add.Wait(kServerStartTimeout), std::optional<int>(0)) << add.Stderr();
  ASSERT_TRUE(secret.has_value());
  EXPECT_EQ(secret->rfind("abt_", 0), 0u) << *secret;
  EXPECT_EQ(ListDatasetsCode(server, *secret), grpc::StatusCode::OK);
  // The database keeps only its hash.
  const std::string db = ReadWholeFile(dir.File("data") + "/db/metadata.sqlite3") +
                         ReadWholeFile(dir.File("data") + "/db/metadata.sqlite3-wal");
  EXPECT_EQ(db.find(*secret), std::string::npos);

  httplib::Client http("127.0.0.1", server.http_port());
  auto anonymous = http.Get("/v1/datasets");
  ASSERT_TRUE(anonymous);
  EXPECT_EQ(anonymous->status, 401);
  auto with_token = http.Get("/v1/datasets", {{"Authorization", "Bearer " + *secret}});
  ASSERT_TRUE(with_token);
  EXPECT_EQ(with_token->status, 200) << with_token->body;

  DaemonProcess list(ASBUILTD_PATH, {"tokens", "list", "--data-dir", dir.File("data")}, dir.File("list.log"));
  const std::optional<std::string> row = list.ReadLine(kServerStartTimeout);
  ASSERT_EQ(list.Wait(kServerStartTimeout), std::optional<int>(0));
  ASSERT_TRUE(row.has_value());
  EXPECT_NE(row->find("ci robot"), std::string::npos);
  EXPECT_EQ(row->find(*secret), std::string::npos);
}

TEST(Security, WithACertificateGrpcAndHttpSpeakTlsOnly) {
  TempDir dir;
  const std::string cert = dir.File("cert.pem");
  const std::string key = dir.File("key.pem");
  const std::string make = "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=localhost -addext "
                           "subjectAltName=IP:127.0.0.1,DNS:localhost -keyout " + key + " -out " + cert +
                           " >/dev/null 2>&1";
  if (std::system(make.c_str()) != 0) GTEST_SKIP() << "no openssl command to make a test certificate";
  RunningServer server(dir.File("data"), dir.File("asbuiltd.log"), {"--tls-cert", cert, "--tls-key", key});
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ReadWholeFile(cert);
  server.set_credentials(grpc::SslCredentials(ssl));
  ASSERT_TRUE(server.Start());
  EXPECT_EQ(ListDatasetsCode(server), grpc::StatusCode::OK);

  auto plain = grpc::CreateChannel("127.0.0.1:" + std::to_string(server.grpc_port()), grpc::InsecureChannelCredentials());
  auto stub = v1::HealthService::NewStub(plain);
  v1::HealthCheckResponse health;
  auto context = CallContext(std::chrono::seconds(5));
  EXPECT_FALSE(stub->Check(context.get(), v1::HealthCheckRequest(), &health).ok());

  httplib::SSLClient https("127.0.0.1", server.http_port());
  https.set_ca_cert_path(cert.c_str());
  https.enable_server_certificate_verification(true);
  auto healthz = https.Get("/healthz");
  ASSERT_TRUE(healthz) << httplib::to_string(healthz.error());
  EXPECT_EQ(healthz->status, 200);
}

TEST(Security, BadTlsFlagsAreStartErrors) {
  TempDir dir;
  DaemonProcess half(ASBUILTD_PATH, {"--tls-cert", dir.File("missing.pem"), "--data-dir", dir.File("data")},
                     dir.File("half.log"));
  EXPECT_EQ(half.Wait(kServerStartTimeout), std::optional<int>(2));
  WriteFile(dir.File("junk.pem"), "not a certificate");
  DaemonProcess junk(ASBUILTD_PATH,
                     {"--listen", "127.0.0.1:0", "--http-listen", "off", "--tls-cert", dir.File("junk.pem"), "--tls-key",
                      dir.File("junk.pem"), "--data-dir", dir.File("data")},
                     dir.File("junk.log"));
  EXPECT_EQ(junk.Wait(kServerStartTimeout), std::optional<int>(1));
  EXPECT_NE(junk.Stderr().find("not a PEM file"), std::string::npos) << junk.Stderr();
}

}  // namespace
}  // namespace asbuilt::testing
