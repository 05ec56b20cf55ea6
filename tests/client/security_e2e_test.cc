// End to end with a server that wants TLS and a bearer token: the client's
// --tls, --tls-ca and
// --token-file work, and a missing token is drawn as a refusal with the
// unreachable exit code.
#include <cstdlib>

#include "client/options.h"
#include "tests/client/e2e_support.h"

namespace motiongraph::testing {
namespace {

class ClientSecurityEndToEndTest : public ClientEndToEndTest {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("client_e2e_security"));
    const std::string& d = *dir_;
    const std::string openssl =
        "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
        "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
        d + "/key.pem -out " + d + "/cert.pem 2> " + d + "/openssl.log";
    ASSERT_EQ(std::system(openssl.c_str()), 0)
        << ReadFile(d + "/openssl.log").value_or("");
    ASSERT_OK(
        WriteFileAtomically(d + "/token", "e2e-secret-token-0123456789\n"));
    auto server = StartServer(
        d + "/server", {"--tls-cert", d + "/cert.pem", "--tls-key",
                        d + "/key.pem", "--auth-token-file", d + "/token"});
    ASSERT_OK(server.status());
    server_ = new ChildProcess(std::move(server->first));
    address_ = new std::string(absl::StrCat("127.0.0.1:", server->second));
  }
};

TEST_F(ClientSecurityEndToEndTest, TlsWithTokenConnectsAndSynthesizes) {
  const int code =
      RunClient("tls", {"--server", *address_, "--tls", "--tls-ca",
                        *dir_ + "/cert.pem", "--token-file", *dir_ + "/token",
                        "--random-walk", "4", "--frames", "30"});
  ASSERT_EQ(code, client::kExitOk) << ClientLog();
  const JsonValue sidecar = Sidecar();
  EXPECT_EQ(sidecar.Find("connection")->string(), "connected");
  EXPECT_GT(sidecar.Find("frames_received")->number(), 0);
}

TEST_F(ClientSecurityEndToEndTest, MissingTokenIsDrawnAsARefusal) {
  const int code =
      RunClient("notoken", {"--server", *address_, "--tls", "--tls-ca",
                            *dir_ + "/cert.pem", "--preset", "line"});
  ASSERT_EQ(code, client::kExitUnreachable) << ClientLog();
  const JsonValue sidecar = Sidecar();
  EXPECT_EQ(sidecar.Find("connection")->string(), "rejected");
  EXPECT_THAT(sidecar.Find("connection_error")->string(),
              ::testing::HasSubstr("UNAUTHENTICATED"));
  const Image image(png_);
  const JsonValue* banner = FindWindow(sidecar, "##error_banner");
  ASSERT_NE(banner, nullptr);
  EXPECT_GT(FractionInRect(image, *banner, IsBannerRed), 0.5);
}

TEST_F(ClientSecurityEndToEndTest, PlaintextClientCannotReachATlsServer) {
  const int code =
      RunClient("plain", {"--server", *address_, "--preset", "line"});
  EXPECT_EQ(code, client::kExitUnreachable) << ClientLog();
  EXPECT_EQ(Sidecar().Find("connection")->string(), "unreachable");
}

}  // namespace
}  // namespace motiongraph::testing
