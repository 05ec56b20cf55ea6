// Integration: TLS (self-signed certificate made at test time with openssl)
// and bearer-token auth (health exempt).
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/server/server_fixture.h"

namespace motiongraph::testing {
namespace {

constexpr char kToken[] = "s3cret-token-for-tests-0123456789";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// cert.pem/key.pem for "localhost" and 127.0.0.1 in `dir`; "" on success.
std::string MakeSelfSignedCert(const ScratchDir& dir) {
  if (std::system("command -v openssl > /dev/null") != 0) {
    return "openssl is not installed (deploy/install-deps.sh installs it)";
  }
  const std::string cmd =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      dir.File("key.pem") + " -out " + dir.File("cert.pem") + " 2> " +
      dir.File("openssl.log");
  if (std::system(cmd.c_str()) != 0) {
    return "openssl failed: " + ReadText(dir.File("openssl.log"));
  }
  return "";
}

grpc::Status ListGraphs(Stub& stub, const std::string& token,
                        const std::string& raw_authorization = "") {
  auto context = MakeContext(std::chrono::seconds(10), token);
  if (!raw_authorization.empty()) {
    context->AddMetadata("authorization", raw_authorization);
  }
  v1::ListGraphsResponse response;
  return stub.ListGraphs(context.get(), {}, &response);
}

class SecurityTest : public ServerTest {};

TEST_F(SecurityTest, TlsServesTlsClientsOnly) {
  ScratchDir dir("tls");
  const std::string error = MakeSelfSignedCert(dir);
  ASSERT_EQ(error, "");
  std::vector<std::string> args = TestGraphArgs();
  args.insert(args.end(), {"--tls-cert", dir.File("cert.pem"), "--tls-key",
                           dir.File("key.pem")});
  auto started = ServerProcess::Start(args, /*wait_serving=*/false);
  ASSERT_TRUE(started.ok()) << started.status();
  server_ = *std::move(started);
  const std::string ca = ReadText(dir.File("cert.pem"));
  ASSERT_TRUE(server_->WaitServing(std::chrono::seconds(60), ca).ok());

  auto tls = MakeStub(MakeChannel(server_->address(), ca));
  EXPECT_TRUE(ListGraphs(*tls, "").ok());
  const StreamResult r = Synthesize(*tls, CircleRequest(1.41));
  EXPECT_TRUE(r.status.ok()) << r.status.error_message();
  auto plain_channel = MakeChannel(server_->address());
  EXPECT_EQ(ListGraphs(*MakeStub(plain_channel), "").error_code(),
            grpc::StatusCode::UNAVAILABLE);
  EXPECT_LT(HealthStatus(plain_channel), 0);
  EXPECT_THAT(server_->Log(), ::testing::HasSubstr("(TLS, no token)"));
}

TEST_F(SecurityTest, BearerTokenIsRequiredExceptForHealth) {
  ScratchDir dir("token");
  { std::ofstream(dir.File("token")) << kToken << "\n"; }
  StartServer({"--auth-token-file", dir.File("token")});  // Health: no token.
  EXPECT_EQ(HealthStatus(channel_), kServing);

  grpc::Status s = ListGraphs(*stub_, "");
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_THAT(s.error_message(), ::testing::HasSubstr("missing"));
  s = ListGraphs(*stub_, "wrong-token-wrong-token");
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_THAT(s.error_message(), ::testing::HasSubstr("wrong bearer token"));
  s = ListGraphs(*stub_, "", std::string("Basic ") + kToken);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(ListGraphs(*stub_, kToken).ok());

  // Streams and stats too; the token never appears in the log.
  const StreamResult denied = Synthesize(*stub_, CircleRequest(1.41));
  EXPECT_EQ(denied.status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  auto context = MakeContext(std::chrono::seconds(30), kToken);
  const StreamResult ok = ReadStream(
      stub_->Synthesize(context.get(), CircleRequest(1.41)), *context);
  EXPECT_TRUE(ok.status.ok()) << ok.status.error_message();
  EXPECT_EQ(Stats(*stub_, "").server_id(), "");
  const auto stats = Stats(*stub_, kToken);
  EXPECT_EQ(CountOf(stats, "ListGraphs", "UNAUTHENTICATED"), 3);
  EXPECT_EQ(CountOf(stats, "Synthesize", "UNAUTHENTICATED"), 1);
  EXPECT_EQ(CountOf(stats, "Synthesize", "OK"), 1);
  EXPECT_THAT(server_->Log(), ::testing::Not(::testing::HasSubstr(kToken)));
}

TEST_F(SecurityTest, UnusableTokenFileIsAStartError) {
  ScratchDir dir("short-token");
  { std::ofstream(dir.File("token")) << "short\n"; }
  auto s = ServerProcess::Start({"--auth-token-file", dir.File("token")});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(),
              ::testing::HasSubstr("expected 16 to 4096"));
  auto missing = ServerProcess::Start({"--auth-token-file", dir.File("nope")});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), ::testing::HasSubstr("code 1"));
}

}  // namespace
}  // namespace motiongraph::testing
