// Drive mode without GL or a server: keys and gamepad to the desired
// velocity, the scripted keys of the headless mode, the input rate and
// keepalive, and a drive's Steer session through a RecordingNetwork.
#include <cmath>

#include "client/app_controller.h"
#include "client/app_drive.h"
#include "client/drive_controller.h"
#include "tests/client/recording_network.h"
#include "tests/util/test_util.h"

namespace motiongraph::client {
namespace {

using testing::RecordingNetwork;
using Call = RecordingNetwork::Call;
constexpr double kPi = 3.14159265358979323846;

DriveKeys Keys(const char* which) {
  DriveKeys k;
  for (const char* c = which; *c != 0; ++c) {
    k.forward |= *c == 'w';
    k.left |= *c == 'a';
    k.back |= *c == 's';
    k.right |= *c == 'd';
    k.run |= *c == 'R';
    k.stop |= *c == ' ';
  }
  return k;
}

TEST(DriveDesireTest, KeysMoveRelativeToTheCameraAtWalkOrRunSpeed) {
  const DriveSettings s;
  // Camera looking along +Z: W is +Z, A is +X (left in a right-handed Y-up
  // frame seen from behind), D is -X.
  DriveDesire w = DesireFrom(Keys("w"), {}, 0.0, s);
  EXPECT_NEAR(w.velocity_m_s.x, 0.0, 1e-9);
  EXPECT_NEAR(w.velocity_m_s.y, s.walk_speed_m_s, 1e-9);
  EXPECT_FALSE(w.running);
  const DriveDesire a = DesireFrom(Keys("a"), {}, 0.0, s);
  EXPECT_NEAR(a.direction_rad, kPi / 2, 1e-9);
  EXPECT_NEAR(a.velocity_m_s.x, s.walk_speed_m_s, 1e-9);
  const DriveDesire d = DesireFrom(Keys("dR"), {}, 0.0, s);
  EXPECT_NEAR(d.velocity_m_s.x, -s.run_speed_m_s, 1e-9);
  EXPECT_TRUE(d.running);
  // Diagonals are not faster; the camera turns the frame.
  const DriveDesire wa = DesireFrom(Keys("wa"), {}, kPi / 2, s);
  EXPECT_NEAR(std::hypot(wa.velocity_m_s.x, wa.velocity_m_s.y),
              s.walk_speed_m_s, 1e-9);
  EXPECT_NEAR(wa.direction_rad, kPi / 2 + kPi / 4, 1e-9);
  // Space, or nothing, stops; the direction stays the camera's.
  EXPECT_EQ(DesireFrom(Keys("w "), {}, 1.0, s).velocity_m_s, glm::dvec2(0.0));
  EXPECT_EQ(DesireFrom(Keys(""), {}, 1.0, s).direction_rad, 1.0);
}

TEST(DriveDesireTest, GamepadStickHasADeadZoneAndTriggersSetTheSpeed) {
  const DriveSettings s;
  GamepadInput pad;
  pad.present = true;
  pad.left_x = 0.1f;  // inside the dead zone: the keys still drive
  pad.left_y = -0.1f;
  EXPECT_NEAR(DesireFrom(Keys("w"), pad, 0.0, s).velocity_m_s.y,
              s.walk_speed_m_s, 1e-9);
  EXPECT_EQ(DesireFrom(Keys(""), pad, 0.0, s).velocity_m_s, glm::dvec2(0.0));
  // Full tilt to the left (GLFW: x right positive) at walking speed.
  pad.left_x = -1.0f;
  pad.left_y = 0.0f;
  DriveDesire left = DesireFrom(Keys("w"), pad, 0.0, s);
  EXPECT_NEAR(left.direction_rad, kPi / 2, 1e-6) << "the stick wins";
  EXPECT_NEAR(glm::length(left.velocity_m_s), s.walk_speed_m_s, 1e-6);
  // Half tilt past the dead zone: a share of the speed.
  pad.left_x = -static_cast<float>(s.dead_zone + 0.5 * (1 - s.dead_zone));
  EXPECT_NEAR(glm::length(DesireFrom({}, pad, 0.0, s).velocity_m_s),
              0.5 * s.walk_speed_m_s, 1e-6);
  pad.left_x = -1.0f;
  pad.right_trigger = 1.0f;
  DriveDesire run = DesireFrom({}, pad, 0.0, s);
  EXPECT_NEAR(glm::length(run.velocity_m_s), s.run_speed_m_s, 1e-6);
  EXPECT_TRUE(run.running);
  pad.right_trigger = -1.0f;
  pad.left_trigger = 1.0f;
  EXPECT_NEAR(glm::length(DesireFrom({}, pad, 0.0, s).velocity_m_s),
              s.slow_speed_m_s, 1e-6);
}

TEST(DriveScriptTest, ParsesKeysAndDurationsAndNamesTheBadStep) {
  auto script = ParseDriveScript("w:2,a+shift:1.5,space:1");
  ASSERT_OK(script.status());
  ASSERT_EQ(script->size(), 3u);
  EXPECT_DOUBLE_EQ((*script)[2].until_s, 4.5);
  EXPECT_TRUE(ScriptKeysAt(*script, 1.9).forward);
  const DriveKeys k = ScriptKeysAt(*script, 2.1);
  EXPECT_TRUE(k.left && k.run && !k.forward);
  EXPECT_TRUE(ScriptKeysAt(*script, 4.0).stop);
  EXPECT_FALSE(ScriptKeysAt(*script, 9.0).forward);
  EXPECT_THAT(ParseDriveScript("w:2,q:1").status().message(),
              ::testing::HasSubstr("step 2: unknown key 'q'"));
  EXPECT_THAT(ParseDriveScript("w:2,a").status().message(),
              ::testing::HasSubstr("step 2 'a': expected KEYS:SECONDS"));
  EXPECT_THAT(ParseDriveScript("w:-1").status().message(),
              ::testing::HasSubstr("step 1"));
  EXPECT_FALSE(ParseDriveScript("").ok());
}

TEST(DriveControllerTest, SendsChangesAtTheRateLimitAndKeepsTheSessionAlive) {
  DriveController c;
  c.set_labels("walk", "run");
  const DriveSettings& s = c.settings();
  const DriveDesire walk = DesireFrom(Keys("w"), {}, 0.0, s);
  const DriveDesire run = DesireFrom(Keys("wR"), {}, 0.0, s);
  const v1::SteerInput first = c.FirstInput(10.0, walk);
  EXPECT_EQ(first.sequence(), 1u);
  EXPECT_EQ(first.label(), "walk");
  EXPECT_NEAR(first.velocity_m_s().z(), s.walk_speed_m_s, 1e-9);
  EXPECT_FALSE(c.Update(10.001, walk)) << "unchanged";
  EXPECT_FALSE(c.Update(10.01, run)) << "sooner than 1/max_rate_hz";
  const auto second = c.Update(10.0 + 1.5 / s.max_rate_hz, run);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->sequence(), 2u);
  EXPECT_EQ(second->label(), "run");
  EXPECT_FALSE(c.Update(10.5, run));
  const auto keepalive =
      c.Update(10.0 + 1.5 / s.max_rate_hz + s.keepalive_s, run);
  ASSERT_TRUE(keepalive) << "repeated so the server does not time out";
  EXPECT_EQ(keepalive->sequence(), 3u);
  EXPECT_EQ(c.sent(), 3u);
}

TEST(AppDriveTest, ADriveIsASteerStreamThatSendsKeysAndEnds) {
  AppState state;
  RecordingNetwork net;
  EXPECT_FALSE(StartDrive(state, net).ok()) << "not connected";
  Connect(state, net);
  v1::GraphSummary g;
  g.set_name("walk-run");
  g.add_labels("walk");
  g.add_labels("run");
  net.events.push_back(
      ConnectResult{net.LastId(Call::kConnect), absl::OkStatus(), {g}, 1.0});
  DrainNetwork(state, net);
  state.now_s = 100.0;
  state.drive.keys = Keys("w");
  ASSERT_OK(StartDrive(state, net));
  EXPECT_EQ(net.Count(Call::kSteer), 1);
  EXPECT_EQ(net.last_steer.graph(), "walk-run");
  EXPECT_EQ(net.last_steer.input().label(), "walk");
  EXPECT_NEAR(net.last_steer.options().start_facing_rad(),
              CameraForwardAngle(state.view.camera), 1e-6);
  EXPECT_TRUE(Driving(state));
  EXPECT_TRUE(state.view.follow);
  // Shift: the next frame sends a run input.
  state.now_s += 0.1;
  state.drive.keys = Keys("wR");
  TickDrive(state, net);
  ASSERT_EQ(net.steer_sent.size(), 1u);
  EXPECT_EQ(net.steer_sent[0].input().label(), "run");
  EXPECT_EQ(net.LastId(Call::kSteerSend), net.LastId(Call::kSteer));
  // Escape (the Cancel action) ends a drive as Stop driving does: an end
  // request, so the motion so far is kept, not a cancelled call.
  ApplyAction(state, net, Action::kCancel);
  EXPECT_EQ(net.Count(Call::kCancel), 0);
  ASSERT_EQ(net.steer_sent.size(), 2u);
  EXPECT_TRUE(net.steer_sent[1].has_end());
  // Ending twice sends nothing more; a second Escape cancels a drive whose
  // end has not come; the stream's end stops the drive.
  StopDrive(state, net);
  EXPECT_EQ(net.steer_sent.size(), 2u);
  ApplyAction(state, net, Action::kCancel);
  EXPECT_EQ(net.Count(Call::kCancel), 1);
  EXPECT_EQ(net.LastId(Call::kCancel), state.drive.stream_id);
  net.events.push_back(StreamEnd{state.drive.stream_id, absl::OkStatus()});
  DrainNetwork(state, net);
  TickDrive(state, net);
  EXPECT_FALSE(Driving(state));
  EXPECT_FALSE(state.drive.active);
}

}  // namespace
}  // namespace motiongraph::client
