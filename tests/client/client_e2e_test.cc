// End to end, under xvfb-run: the real motiongraph-server on loopback and the
// real client in headless mode. The client writes a PNG and a sidecar with the
// screen positions of the path, trail and skeleton; the test checks that those
// pixels really show the blue path, red trail and the character, and that a
// missing server is drawn as an error and reported by the exit code.
#include "client/options.h"
#include "tests/client/e2e_support.h"

namespace motiongraph::testing {
namespace {

using client::kExitGraphics;
using client::kExitOk;
using client::kExitUnreachable;

TEST_F(ClientEndToEndTest, CirclePathShowsSkeletonPathAndTrail) {
  const int code = RunClient("circle", {"--server", *address_, "--preset",
                                        "circle", "--frames", "480"});
  ASSERT_EQ(code, kExitOk) << ClientLog();
  const Image image(png_);
  ASSERT_TRUE(image.ok()) << png_;
  const JsonValue sidecar = Sidecar();
  EXPECT_EQ(image.width(), sidecar.Find("framebuffer")->array()[0].number());
  EXPECT_EQ(sidecar.Find("connection")->string(), "connected");
  EXPECT_GT(sidecar.Find("frames_received")->number(), 100);
  EXPECT_GT(sidecar.Find("current_frame")->number(), 60)
      << "mid-walk, not at the start";

  const Hits path = CheckPoints(image, sidecar, "path", 3, IsPathBlue);
  // The newest part of the trail runs under the character and its shadow.
  const Hits trail = CheckPoints(image, sidecar, "trail", 3, IsTrailRed, 0.0,
                                 MaskAround(sidecar, "skeleton", 20.0));
  const Hits skeleton = CheckPoints(image, sidecar, "skeleton", 2, IsSkin);
  EXPECT_GE(path.visible, 50);
  EXPECT_GE(trail.visible, 20);
  EXPECT_GE(skeleton.visible, 15);
  EXPECT_GE(path.fraction(), 0.9) << path.hits << " of " << path.visible;
  EXPECT_GE(trail.fraction(), 0.9) << trail.hits << " of " << trail.visible;
  EXPECT_GE(skeleton.fraction(), 0.9)
      << skeleton.hits << " of " << skeleton.visible;
  // The same checks 25 pixels off the drawn positions find little: the pixels
  // are where the projection says, not everywhere.
  EXPECT_LT(CheckPoints(image, sidecar, "path", 3, IsPathBlue, 25.0).fraction(),
            0.3);
  EXPECT_LT(CheckPoints(image, sidecar, "skeleton", 2, IsSkin, 60.0).fraction(),
            0.3);
  std::printf("[e2e] path %d/%d, trail %d/%d, skeleton %d/%d pixels found\n",
              path.hits, path.visible, trail.hits, trail.visible, skeleton.hits,
              skeleton.visible);
}

TEST_F(ClientEndToEndTest, ServerGoneShowsTheErrorAndExitsUnreachable) {
  // A server that existed and is gone: its port is free again.
  auto server = StartServer(*dir_ + "/gone");
  ASSERT_OK(server.status());
  const std::string address = absl::StrCat("127.0.0.1:", server->second);
  server->first.Stop();
  const int code =
      RunClient("gone", {"--server", address, "--preset", "circle"});
  ASSERT_EQ(code, kExitUnreachable) << ClientLog();
  const JsonValue sidecar = Sidecar();
  EXPECT_EQ(sidecar.Find("connection")->string(), "unreachable");
  EXPECT_THAT(sidecar.Find("connection_error")->string(),
              ::testing::HasSubstr("UNAVAILABLE"));
  const Image image(png_);
  ASSERT_TRUE(image.ok());
  const JsonValue* banner = FindWindow(sidecar, "##error_banner");
  ASSERT_NE(banner, nullptr) << "no error banner drawn";
  ASSERT_GT(banner->array()[2].number() * banner->array()[3].number(), 10000);
  EXPECT_GT(FractionInRect(image, *banner, IsBannerRed), 0.5)
      << "the banner's pixels are red";
  EXPECT_THAT(ClientLog(), ::testing::HasSubstr("connection unreachable"));
}

TEST_F(ClientEndToEndTest, RandomWalkShowsTheSkeleton) {
  const int code = RunClient("walk", {"--server", *address_, "--random-walk",
                                      "6", "--frames", "90", "--follow"});
  ASSERT_EQ(code, kExitOk) << ClientLog();
  const Image image(png_);
  const JsonValue sidecar = Sidecar();
  const Hits skeleton = CheckPoints(image, sidecar, "skeleton", 2, IsSkin);
  EXPECT_GE(skeleton.visible, 15);
  EXPECT_GE(skeleton.fraction(), 0.9)
      << skeleton.hits << " of " << skeleton.visible;
  EXPECT_EQ(sidecar.Find("path")->array().size(), 0u);
}

TEST_F(ClientEndToEndTest, ShaderCompileErrorIsReportedWithTheLog) {
  const std::string shaders = *dir_ + "/broken-shaders";
  std::filesystem::create_directories(shaders);
  for (const auto& entry : std::filesystem::directory_iterator(MG_SHADER_DIR)) {
    std::filesystem::copy_file(
        entry.path(), shaders + "/" + entry.path().filename().string(),
        std::filesystem::copy_options::overwrite_existing);
  }
  ASSERT_OK(WriteFileAtomically(
      shaders + "/floor.frag",
      "#version 330 core\nout vec4 c;\nvoid main() { c = oops; }\n"));
  const int code =
      RunClient("shader", {"--server", *address_, "--preset", "line",
                           "--frames", "10", "--shaders", shaders});
  EXPECT_EQ(code, kExitGraphics) << ClientLog();
  const JsonValue sidecar = Sidecar();
  const std::string error = sidecar.Find("shader_error")->string();
  EXPECT_THAT(error, ::testing::HasSubstr("floor.frag: compile failed"));
  EXPECT_THAT(error, ::testing::HasSubstr("oops"))
      << "the driver's info log is kept";
  EXPECT_NE(FindWindow(sidecar, "Shader error"), nullptr)
      << "the error is shown in the UI";
}

}  // namespace
}  // namespace motiongraph::testing
