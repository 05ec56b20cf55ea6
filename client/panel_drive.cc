// The Drive section of the sidebar and the drive rows of the Metrics overlay
// (see drive_ui.h).
#include <string>

#include "absl/strings/str_format.h"
#include "client/app_drive.h"
#include "client/drive_ui.h"
#include "client/panels.h"
#include "client/ui_style.h"
#include "common/synthesis/steering_parameters.h"

namespace motiongraph::client {
namespace {

// The Metrics overlay's rows (panels.h).
void Row(const char* name, const std::string& value,
         const char* tooltip = nullptr) {
  MetricRow(name, value, tooltip);
}

std::string Ms(std::optional<double> s) {
  return s ? absl::StrFormat("%.0f ms", 1000 * *s) : std::string("-");
}

}  // namespace

void DrawDrivePanel(AppState& state) {
  if (!ImGui::CollapsingHeader("Drive", ImGuiTreeNodeFlags_DefaultOpen)) return;
  AppState::Drive& d = state.drive;
  const bool driving = Driving(state);
  const std::string blocked = driving ? "" : DriveBlockedReason(state);
  ActionButton(state, driving ? "Stop driving" : "Drive", Action::kDrive,
               blocked.c_str(), ImVec2(-1.0f, 0.0f));
  ImGui::TextWrapped(
      "W A S D or arrows move where the camera looks, Shift runs, Space "
      "stops. Gamepad: left stick; right trigger faster, left trigger "
      "slower.");
  ImGui::TextColored(
      kColorMuted, "Gamepad: %s",
      d.gamepad_name.empty() ? "none connected" : d.gamepad_name.c_str());
  ImGui::BeginDisabled(driving);
  ImGui::SliderFloat("Walk m/s", &d.walk_speed_m_s, 0.3f, 2.5f, "%.2f");
  ImGui::SliderFloat("Run m/s", &d.run_speed_m_s, 1.5f, 6.0f, "%.2f");
  namespace sp = steering_parameters;
  ImGui::SliderFloat("Lead s", &d.lead_s, 0.02f,
                     static_cast<float>(sp::kLead.max), "%.2f");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", sp::kLead.help.data());
  ImGui::Checkbox("Branch and bound", &d.branch_and_bound);
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "Plan graph walks (Kovar's blends) instead of motion matching: "
        "answers later");
  }
  ImGui::EndDisabled();
  ActionButton(state, "Record to BVH...", Action::kExportMotion,
               state.synthesis.stream.frames() > 0 ? "" : "Drive first",
               ImVec2(-1.0f, 0.0f));
}

void DrawDriveMetricRows(const AppState& state) {
  const AppState::Drive& d = state.drive;
  if (d.stream_id == 0 || d.stream_id != state.synthesis.stream_id) return;
  const DriveController& c = d.controller;
  Row("Input -> frame",
      absl::StrFormat("%s (median %s)", Ms(c.last_round_trip_s()),
                      Ms(c.median_round_trip_s())),
      "Wall time from sending an input to receiving the first frame the "
      "server planned with it (network and planning)");
  Row("Turn 10 deg",
      absl::StrFormat("%s (median %s)", Ms(c.last_turn_response_s()),
                      Ms(c.median_turn_response_s())),
      "Motion time from the server receiving a change of direction of 45 "
      "degrees or more to the root heading having turned 10 degrees towards "
      "it (includes the lead)");
  const PlaybackClock& clock = state.playback.clock;
  Row("Display lag",
      absl::StrFormat("%.0f ms behind the newest frame; server lead %.0f ms",
                      1000 * (clock.available_duration_s() - clock.time_s()),
                      1000 * d.last_lead_s),
      "How far playback runs behind the frames received, and how far ahead "
      "of its clock the server generated the newest chunk");
  Row("Inputs sent",
      absl::StrFormat("%llu", static_cast<unsigned long long>(c.sent())));
  if (const auto& summary = state.synthesis.stream.summary();
      summary && summary->has_steer()) {
    const v1::SteerSummary& s = summary->steer();
    Row("Server turn 10 deg",
        absl::StrFormat("p50 %.0f ms, p95 %.0f ms over %d turns",
                        1000 * s.turn_response_p50_s(),
                        1000 * s.turn_response_p95_s(), s.turns()));
    Row("Server cost",
        absl::StrFormat("%.2f ms CPU per s, %d late frames",
                        1000 * s.cpu_s_per_motion_s(), s.late_frames()));
  }
}

}  // namespace motiongraph::client
