// The gateway's static folder (traversal attempts over a raw socket, so no
// HTTP client normalises them away) and HTTPS with a certificate made here.
#include <httplib.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "server/gateway/gateway.h"
#include "server/gateway/gateway_test_util.h"
#include "tests/support/test_support.h"

namespace asbuilt::gateway {
namespace {

namespace fs = std::filesystem;
using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;
using testing::HealthServer;
using testing::RawGet;
using testing::RawStatus;

class GatewayStaticTest : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = temp_.path() / "site";
    fs::create_directories(site_ / "js");
    WriteFile((site_ / "index.html").string(), "<!doctype html><h1>AsBuilt</h1>");
    WriteFile((site_ / "js" / "app.js").string(), "console.log('dashboard');");
    WriteFile((site_ / "empty.txt").string(), "");
    WriteFile((temp_.path() / "secret.txt").string(), "TOP SECRET");
    fs::create_symlink(temp_.path() / "secret.txt", site_ / "link.txt");
    GatewayOptions options = backend_.Options();
    options.static_dir = site_;
    Result<std::unique_ptr<Gateway>> started = Gateway::Start(std::move(options));
    ASSERT_TRUE(started.ok()) << started.error().message;
    gateway_ = std::move(started.value());
  }

  httplib::Client Client() { return httplib::Client("127.0.0.1", gateway_->port()); }

  TempDir temp_;
  fs::path site_;
  HealthServer backend_;
  std::unique_ptr<Gateway> gateway_;
};

TEST_F(GatewayStaticTest, ServesIndexAndFilesWithTheirTypes) {
  auto index = Client().Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->body, "<!doctype html><h1>AsBuilt</h1>");
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  auto script = Client().Get("/js/app.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_EQ(script->body, "console.log('dashboard');");
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(script->get_header_value("Content-Length"), "25");
  auto empty = Client().Get("/empty.txt");
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->status, 200);
  EXPECT_TRUE(empty->body.empty());
  auto head = Client().Head("/js/app.js");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 200);
  EXPECT_TRUE(head->body.empty());
  // API paths never fall through to files.
  auto api = Client().Get("/v1/index.html");
  ASSERT_TRUE(api);
  EXPECT_EQ(api->status, 404);
}

TEST_F(GatewayStaticTest, ByteRangesOfAFile) {
  auto part = Client().Get("/js/app.js", {{"Range", "bytes=8-10"}});
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->body, "log");
  EXPECT_EQ(part->get_header_value("Content-Range"), "bytes 8-10/25");
}

TEST_F(GatewayStaticTest, TraversalAndSymlinksOutAreRefused) {
  const int port = gateway_->port();
  for (const char* target : {"/../secret.txt", "/js/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E/%2e%2e/etc/passwd",
                             "/js/%2e%2e/%2e%2e/secret.txt", "/..%2fsecret.txt", "/%2e%2e%2fsecret.txt",
                             "/../../../../../../etc/passwd", "/link.txt", "/js/..%5c..%5csecret.txt",
                             "/index.html%00.js", "//etc/passwd"}) {
    const std::string response = RawGet(port, target);
    EXPECT_EQ(RawStatus(response), 404) << target << "\n" << response;
    EXPECT_EQ(response.find("TOP SECRET"), std::string::npos) << target;
    EXPECT_EQ(response.find("root:"), std::string::npos) << target;
  }
  // The same server still serves what it should.
  EXPECT_EQ(RawStatus(RawGet(port, "/js/app.js")), 200);
}

// A self-signed certificate for 127.0.0.1, written as PEM files.
bool WriteSelfSignedCertificate(const std::string& cert_path, const std::string& key_path) {
  EVP_PKEY* key = EVP_EC_gen("P-256");
  X509* cert = X509_new();
  if (key == nullptr || cert == nullptr) return false;
  ASN1_INTEGER_set(X509_get_serialNumber(cert), 1);
  X509_gmtime_adj(X509_getm_notBefore(cert), 0);
  X509_gmtime_adj(X509_getm_notAfter(cert), 24 * 3600);
  X509_set_pubkey(cert, key);
  X509_NAME* name = X509_get_subject_name(cert);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("127.0.0.1"), -1, -1, 0);
  X509_set_issuer_name(cert, name);
  bool ok = X509_sign(cert, key, EVP_sha256()) > 0;
  FILE* cert_file = std::fopen(cert_path.c_str(), "wb");
  FILE* key_file = std::fopen(key_path.c_str(), "wb");
  ok = ok && cert_file && key_file && PEM_write_X509(cert_file, cert) == 1 &&
       PEM_write_PrivateKey(key_file, key, nullptr, nullptr, 0, nullptr, nullptr) == 1;
  if (cert_file) std::fclose(cert_file);
  if (key_file) std::fclose(key_file);
  X509_free(cert);
  EVP_PKEY_free(key);
  return ok;
}

TEST(GatewayTls, ServesHttpsWithTheGivenCertificate) {
  TempDir temp;
  ASSERT_TRUE(WriteSelfSignedCertificate(temp.File("cert.pem"), temp.File("key.pem")));
  HealthServer backend;
  GatewayOptions options = backend.Options();
  options.tls_cert = temp.File("cert.pem");
  options.tls_key = temp.File("key.pem");
  Result<std::unique_ptr<Gateway>> started = Gateway::Start(std::move(options));
  ASSERT_TRUE(started.ok()) << started.error().message;
  EXPECT_TRUE((*started)->tls());

  httplib::SSLClient tls_client("127.0.0.1", (*started)->port());
  tls_client.set_ca_cert_path(temp.File("cert.pem").c_str());
  tls_client.enable_server_certificate_verification(true);
  auto healthz = tls_client.Get("/healthz");
  ASSERT_TRUE(healthz) << httplib::to_string(healthz.error());
  EXPECT_EQ(healthz->status, 200);
  EXPECT_EQ(healthz->body, "ok\n");

  // Plain HTTP to the TLS port gets no answer.
  httplib::Client plain("127.0.0.1", (*started)->port());
  plain.set_read_timeout(std::chrono::seconds(5));
  auto refused = plain.Get("/healthz");
  EXPECT_TRUE(!refused || refused->status != 200);
}

TEST(GatewayTls, AKeyThatIsNotPemIsInvalidArgument) {
  TempDir temp;
  ASSERT_TRUE(WriteSelfSignedCertificate(temp.File("cert.pem"), temp.File("key.pem")));
  WriteFile(temp.File("garbage.pem"), "-----BEGIN PRIVATE KEY-----\nnot a key\n-----END PRIVATE KEY-----\n");
  HealthServer backend;
  GatewayOptions options = backend.Options();
  options.tls_cert = temp.File("cert.pem");
  options.tls_key = temp.File("garbage.pem");
  Result<std::unique_ptr<Gateway>> started = Gateway::Start(std::move(options));
  ASSERT_FALSE(started.ok());
  EXPECT_EQ(started.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(started.error().message.find("garbage.pem"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::gateway
