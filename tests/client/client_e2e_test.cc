// End to end, under xvfb-run: the real motiongraph-server on loopback and the
// real client in headless mode. The client writes a PNG and a sidecar with the
// screen positions of the path, trail and skeleton; the test checks that those
// pixels really show the blue path, red trail and the character, and that a
// missing server is drawn as an error and reported by the exit code.
#include <cmath>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/options.h"
#include "tests/client/e2e_support.h"

namespace motiongraph::testing {
namespace {

using client::kExitGraphics;
using client::kExitOk;
using client::kExitUnreachable;

TEST_F(ClientEndToEndTest, CirclePathShowsSkeletonPathAndTrail) {
  // About 1 frame in 8 of this walk has no planted foot, and which frame is
  // shown depends on when frames arrived: a shot without one is taken again
  // a few frames later, so the ring check below always runs.
  int planted = 0;
  for (int attempt = 0; attempt < 4 && planted == 0; ++attempt) {
    const int code =
        RunClient("circle", {"--server", *address_, "--preset", "circle",
                             "--frames", absl::StrCat(480 + 5 * attempt)});
    ASSERT_EQ(code, kExitOk) << ClientLog();
    planted = static_cast<int>(Sidecar().Find("planted_now")->number());
  }
  ASSERT_GT(planted, 0) << "four shots without a planted foot";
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
  // Foot contacts: most received frames have a planted joint, and the shown
  // frame draws an amber ring under each of its planted joints, where the
  // sidecar says (the count is the stream's own for that frame).
  EXPECT_GT(sidecar.Find("contact_frames")->number(),
            0.5 * sidecar.Find("frames_received")->number());
  const Hits contacts =
      CheckPoints(image, sidecar, "contacts", 12, IsContactAmber);
  EXPECT_GT(contacts.visible, 0);
  EXPECT_EQ(sidecar.Find("contacts")->array().size(),
            static_cast<std::size_t>(planted));
  EXPECT_LE(planted, 4);
  EXPECT_EQ(contacts.hits, contacts.visible);
  EXPECT_EQ(
      CheckPoints(image, sidecar, "contacts", 12, IsContactAmber, 80.0).hits,
      0);
  std::printf(
      "[e2e] path %d/%d, trail %d/%d, skeleton %d/%d, contacts %d/%d pixels "
      "found\n",
      path.hits, path.visible, trail.hits, trail.visible, skeleton.hits,
      skeleton.visible, contacts.hits, contacts.visible);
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

// Walk here, run there from a path file: its per-segment labels are kept
// (the client dropped them and the run was walked) and sent, and the
// server's walk-run serves both over its bridges.
TEST_F(ClientEndToEndTest, APathFileAskingToWalkThenRunIsServed) {
  const std::string file = *dir_ + "/walk_run.json";
  ASSERT_OK(WriteFileAtomically(
      file, R"({"points": [[0, 0], [0, 6], [1, 8], [3, 9], [12, 9]],)"
            R"( "labels": ["walk", "walk", "run", "run"]})"));
  const int code = RunClient("kinds", {"--server", *address_, "--path", file,
                                       "--wait-summary", "--frames", "60"});
  ASSERT_EQ(code, kExitOk) << ClientLog();
  const JsonValue sidecar = Sidecar();
  const auto& kinds = sidecar.Find("path_kinds")->array();
  ASSERT_EQ(kinds.size(), 2u);
  EXPECT_EQ(kinds[0].string(), "walk");
  EXPECT_EQ(kinds[1].string(), "run");
  const double mismatched = sidecar.Find("label_mismatch_frames")->number();
  EXPECT_GE(mismatched, 0) << "a summary arrived";
  EXPECT_LT(mismatched, 0.1 * sidecar.Find("frames_received")->number());
}

// Drive mode with synthesized keys: W (forward, where the camera looks) for
// 3 s, then A (left) for 3 s, over a real Steer stream. The root must have
// moved and turned left by about 90°, and on screen the played trail must run
// up the picture and then to the left.
TEST_F(ClientEndToEndTest, DriveWithKeysTurnsTheCharacterLeftOnScreen) {
  const int code =
      RunClient("drive", {"--server", *address_, "--drive", "w:3,a:3",
                          "--frames", "100000", "--camera-distance", "11",
                          "--camera-pitch", "0.9", "--hide-metrics"});
  ASSERT_EQ(code, kExitOk) << ClientLog();
  const JsonValue sidecar = Sidecar();
  const JsonValue* drive = sidecar.Find("drive");
  ASSERT_NE(drive, nullptr) << ClientLog();
  EXPECT_GE(drive->Find("inputs_sent")->number(), 2);
  const auto& a = drive->Find("root_first")->array();
  const auto& b = drive->Find("root_shown")->array();
  const double moved =
      std::hypot(b[0].number() - a[0].number(), b[1].number() - a[1].number());
  EXPECT_GT(moved, 3.0) << "6 s of walking";
  const double turned = drive->Find("heading_turned_rad")->number();
  EXPECT_GT(turned, 50 * M_PI / 180) << "A turns left (positive)";
  EXPECT_LT(turned, 130 * M_PI / 180);
  const double response = drive->Find("turn_response_median_s")->number();
  EXPECT_GT(response, 0.0) << "the client measured the turn";
  EXPECT_LT(response, 1.0);

  const Image image(png_);
  ASSERT_TRUE(image.ok()) << png_;
  const Hits trail = CheckPoints(image, sidecar, "trail", 3, IsTrailRed, 0.0,
                                 MaskAround(sidecar, "skeleton", 20.0));
  EXPECT_GE(trail.visible, 20);
  EXPECT_GE(trail.fraction(), 0.8) << trail.hits << " of " << trail.visible;
  const Hits skeleton = CheckPoints(image, sidecar, "skeleton", 2, IsSkin);
  EXPECT_GE(skeleton.fraction(), 0.8)
      << skeleton.hits << " of " << skeleton.visible;
  // The trail on screen (pixels, y down): its first fifth goes up the
  // picture, its last fifth to the left.
  std::vector<std::pair<double, double>> points;
  for (const JsonValue& p : sidecar.Find("trail")->array()) {
    points.emplace_back(p.array()[0].number(), p.array()[1].number());
  }
  ASSERT_GE(points.size(), 20u);
  const std::size_t fifth = points.size() / 5;
  const auto& p0 = points[0];
  const auto& p1 = points[fifth];
  const auto& q0 = points[points.size() - 1 - fifth];
  const auto& q1 = points.back();
  EXPECT_LT(p1.second - p0.second, -2 * std::fabs(p1.first - p0.first))
      << "first the trail runs up the screen";
  EXPECT_LT(q1.first - q0.first, -2 * std::fabs(q1.second - q0.second))
      << "then to the left";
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
