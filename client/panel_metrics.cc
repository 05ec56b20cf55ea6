// The metrics overlay (top right of the 3D view) and the timeline (bottom bar).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/app_drive.h"
#include "client/drive_ui.h"
#include "client/panels.h"
#include "client/ui_style.h"

namespace motiongraph::client {
namespace {

// `value` in the current column, broken into lines at spaces only where it
// is wider than the column (ImGui's own wrapping also breaks inside numbers,
// after their '.'); a single word wider than the column stays whole.
void WrappedValue(const std::string& value) {
  const float width = ImGui::GetContentRegionAvail().x;
  std::string line;
  std::size_t start = 0;
  while (start <= value.size()) {
    std::size_t end = value.find(' ', start);
    if (end == std::string::npos) end = value.size();
    const std::string word = value.substr(start, end - start);
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && ImGui::CalcTextSize(longer.c_str()).x > width) {
      ImGui::TextUnformatted(line.c_str());
      line = word;
    } else {
      line = longer;
    }
    start = end + 1;
  }
  ImGui::TextUnformatted(line.c_str());
}

// The overlay's rows, shorter to read below.
void Row(const char* name, const std::string& value,
         const char* tooltip = nullptr) {
  MetricRow(name, value, tooltip);
}

// How a drive ended, from its summary (SteerSummary.end_reason).
std::string DriveEndText(const v1::SteerSummary& steer) {
  switch (steer.end_reason()) {
    case v1::SteerSummary::END_REASON_CLIENT:
      return "ended here";
    case v1::SteerSummary::END_REASON_SESSION_LIMIT:
      return "at the server's session limit (--max-steer-session-s)";
    case v1::SteerSummary::END_REASON_IDLE:
      return "by the server: no input for --steer-idle-timeout-s";
    case v1::SteerSummary::END_REASON_DRAINING:
      return "by the server: it is shutting down";
    default:
      return "-";
  }
}

// A drive's summary: what it was and how it ended. The path rows (deviation,
// cross-track, feet, transitions' jumps, first chunk) mean nothing for it:
// there is no path, and the server measures no feet or jumps for a drive.
void DriveSummaryRows(const v1::StreamSummary& summary) {
  const v1::Metrics& m = summary.metrics();
  Row("Drive", DriveEndText(summary.steer()));
  Row("Duration",
      absl::StrFormat("%.2f s, %d frames", m.duration_s(), summary.frames()));
  Row("Transitions", absl::StrFormat("%d (%d frames)", m.transitions_used(),
                                     m.transition_frames()));
  Row("Server time", absl::StrFormat("%.3f s", summary.server_wall_s()));
}

void ServerMetrics(const v1::StreamSummary& summary, bool random_walk) {
  const v1::Metrics& m = summary.metrics();
  if (summary.has_steer()) {
    DriveSummaryRows(summary);
    return;
  }
  if (!random_walk) {
    Row("RMS deviation", absl::StrFormat("%.3f m", m.rms_deviation_m()),
        "Root mean square distance between the root on the floor and the path "
        "at the same arc "
        "length");
    Row("Max deviation", absl::StrFormat("%.3f m", m.max_deviation_m()));
    Row("Path error",
        absl::StrFormat("%.2f m2 (%.4f/frame)", m.total_path_error_m2(),
                        m.mean_path_error_per_frame_m2()),
        "The seed's Total Path Error: sum over frames of |r_f - P(s_f)|^2");
  }
  Row("Footslide",
      absl::StrFormat("%.4f m/trans. frame",
                      m.avg_footslide_per_transition_frame_m()),
      "Average foot slide per transition frame while a foot is in contact");
  Row("Planted drift",
      absl::StrFormat("%.3f cm/frame, skate %.1f%%",
                      100.0 * m.mean_slide_per_contact_m(),
                      100.0 * m.skate_ratio()),
      "Mean slide of a planted ankle or toe per contact frame; skate: share "
      "of contact frames sliding faster than 0.225 m/s");
  if (m.cleanup()) {
    Row("Cleanup",
        absl::StrFormat(
            "IK %.2f mm, root %.1f cm, %.2f ms/s", 1000.0 * m.ik_max_error_m(),
            100.0 * m.max_root_shift_m(), m.cleanup_cpu_ms_per_motion_s()),
        "Footskate cleanup: largest IK target error, largest root move, CPU "
        "per second of motion");
    Row("Speed limit",
        absl::StrFormat("%d leg-frames, lag %.1f cm",
                        m.speed_limited_leg_frames(),
                        100.0 * m.max_speed_limited_lag_m()),
        "Leg-frames the cleanup slowed (leg joints without a full lock held "
        "to their fastest in the source; a foot held by one lock turning no "
        "faster), and how far an ankle lagged meanwhile");
  } else {
    Row("Cleanup", "off");
  }
  Row("Transition jump",
      absl::StrFormat("%.1f rad/s (%s; source p99 %.1f)",
                      m.max_transition_jump_rad_s(),
                      m.transition_blend() == v1::TRANSITION_BLEND_INERTIALIZED
                          ? "inertialized"
                          : "linear",
                      m.source_jump_p99_rad_s()),
      "Largest joint-velocity jump in and next to transitions");
  // Zero: the server did not measure it (a drive's summary, an older server).
  Row("Fastest joint",
      m.max_rotation_speed_over_source_max() > 0
          ? absl::StrFormat("%.2fx its fastest in the source",
                            m.max_rotation_speed_over_source_max())
          : std::string("-"),
      "Largest joint rotation speed over the fastest that joint turns in the "
      "graph's source clips: above 1 a joint pops");
  Row("Transitions", absl::StrFormat("%d (%d frames)", m.transitions_used(),
                                     m.transition_frames()));
  Row("Duration",
      absl::StrFormat("%.2f s, %d frames", m.duration_s(), summary.frames()));
  Row("Search CPU", absl::StrFormat("%.3f s (%.3f s per s)", m.search_cpu_s(),
                                    m.search_cpu_s_per_motion_s()));
  Row("First chunk",
      absl::StrFormat("%.3f s CPU, %.3f s wall", m.first_chunk_cpu_s(),
                      m.first_chunk_wall_s()),
      "On the server: search CPU time and wall time until the first chunk was "
      "sent");
  Row("Expansions",
      absl::StrFormat("%lld", static_cast<long long>(m.expansions())));
  Row("Cross-track",
      absl::StrFormat("%.3f m RMS, %.3f m max", m.rms_cross_track_m(),
                      m.max_cross_track_m()),
      "Distance from the root to the nearest point of the path, whatever the "
      "timing: how far the character strays from the drawn line");
  Row("Path left out",
      m.follow_tolerance_m() > 0
          ? absl::StrFormat("%.3f m (tolerance %.2f m)", m.max_path_miss_m(),
                            m.follow_tolerance_m())
          : absl::StrFormat("%.3f m", m.max_path_miss_m()),
      "How far the drawn path gets from the walk when both are traced in "
      "order: a corner cut, a loop, a spike or a retraced stretch not walked. "
      "Beyond the follow tolerance the walk did not follow");
  if (m.label_mismatch_frames() > 0) {
    Row("Other kind",
        absl::StrFormat("%d of %d frames", m.label_mismatch_frames(),
                        summary.frames()),
        "Frames that played another kind of motion than the path asks for "
        "there: a few are a switch between kinds, many mean the graph has no "
        "way from one kind to the next");
  }
  std::string outcome = OutcomeText(summary);
  if (!random_walk && summary.outcome() != v1::OUTCOME_REACHED_END &&
      summary.outcome() != v1::OUTCOME_UNSPECIFIED) {
    outcome += absl::StrFormat(" (ended %.2f m from the end)",
                               summary.end_distance_m());
  }
  Row("Outcome", outcome);
  Row("Server time", absl::StrFormat("%.3f s", summary.server_wall_s()));
}

}  // namespace

void MetricRow(const char* name, const std::string& value,
               const char* tooltip) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextColored(kColorMuted, "%s", name);
  if (tooltip != nullptr && ImGui::IsItemHovered())
    ImGui::SetTooltip("%s", tooltip);
  ImGui::TableNextColumn();
  ImGui::PushFont(MonoFont());
  // A value longer than the column wraps onto the next line instead of
  // running past the overlay's edge (the cleanup, transition and drive rows
  // did at the default width).
  WrappedValue(value);
  ImGui::PopFont();
}

void DrawMetricsPanel(AppState& state, const UiLayout& layout) {
  state.view.metrics_panel_bottom_y = 0.0f;
  if (!state.view.show_metrics) return;
  const StreamAssembler& stream = state.synthesis.stream;
  const float margin = layout.margin;
  const float width = layout.metrics_width;
  ImGui::SetNextWindowPos(
      ImVec2(layout.view_max.x - margin, layout.view_min.y + margin),
      ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  // No taller than the 3D view (it covered the timeline in a 1024x600
  // window); the rest scrolls.
  const float max_height =
      std::max(100.0f, layout.view_max.y - layout.view_min.y - 2 * margin);
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0.0f),
                                      ImVec2(width, max_height));
  ImGui::SetNextWindowBgAlpha(0.88f);
  constexpr ImGuiWindowFlags kFlags =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
      ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
      ImGuiWindowFlags_AlwaysAutoResize;
  const bool open = ImGui::Begin("Metrics", &state.view.show_metrics, kFlags);
  state.view.metrics_panel_left_x = ImGui::GetWindowPos().x;
  state.view.metrics_panel_bottom_y =
      ImGui::GetWindowPos().y + ImGui::GetWindowHeight();
  if (!open) {
    ImGui::End();
    return;
  }
  constexpr ImGuiTableFlags kTable =
      ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg;
  if (ImGui::BeginTable("##metrics", 2, kTable)) {
    ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
    if (stream.summary()) {
      ServerMetrics(*stream.summary(), state.synthesis.random_walk);
    } else if (stream.phase() == StreamPhase::kIdle) {
      Row("Motion", "none yet: press Generate");
    } else {
      Row("Summary", !stream.active() ? "not received"
                     : Driving(state) ? "when the drive ends"
                                      : "when the search ends");
    }
    const auto ttff = stream.time_to_first_frame_s();
    Row("First frame",
        ttff ? absl::StrFormat("%.3f s after the request", *ttff) : "-",
        "Measured by this client: request sent to first frame received "
        "(playback starts then)");
    Row("Received", absl::StrFormat("%d frames in %d chunks", stream.frames(),
                                    stream.chunks()));
    if (stream.out_of_order_chunks() + stream.duplicate_chunks() > 0) {
      Row("Reordered",
          absl::StrFormat("%d early, %d repeated", stream.out_of_order_chunks(),
                          stream.duplicate_chunks()));
    }
    DrawDriveMetricRows(state);
    Row("Render",
        absl::StrFormat("%.2f ms/frame, %.0f fps", state.render.frame_ms,
                        state.render.fps),
        "CPU time to build and draw a frame (scene and panels), smoothed");
    ImGui::EndTable();
  }
  const auto& history = stream.progress_history();
  if (history.size() >= 2) {
    std::vector<float> values;
    for (const ProgressSample& s : history)
      values.push_back(static_cast<float>(s.progress));
    const std::string label = absl::StrFormat("search progress over %.2f s",
                                              history.back().since_request_s);
    ImGui::PlotLines("##progress", values.data(),
                     static_cast<int>(values.size()), 0, label.c_str(), 0.0f,
                     1.0f,
                     ImVec2(ImGui::GetContentRegionAvail().x,
                            42.0f * state.render.ui_scale));
  }
  ImGui::End();
}

void DrawTimeline(AppState& state, const UiLayout& layout) {
  if (!state.view.show_ui) return;
  PlaybackClock& clock = state.playback.clock;
  const StreamAssembler& stream = state.synthesis.stream;
  ImGui::SetNextWindowPos(
      ImVec2(layout.sidebar_width, layout.display.y - layout.timeline_height));
  ImGui::SetNextWindowSize(
      ImVec2(layout.display.x - layout.sidebar_width, layout.timeline_height));
  constexpr ImGuiWindowFlags kFlags =
      ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoScrollbar |
      ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::Begin("##timeline", nullptr, kFlags);
  const bool has_motion = clock.available_frames() > 0;
  ImGui::BeginDisabled(!has_motion);
  const float button = ImGui::GetFrameHeight() * 1.6f;
  ActionButton(state, "|<", Action::kRestart, "", ImVec2(button, 0));
  ImGui::SameLine();
  ActionButton(state, "<", Action::kStepBack, "", ImVec2(button, 0));
  ImGui::SameLine();
  ActionButton(state, clock.playing() ? "Pause" : "Play", Action::kPlayPause,
               "", ImVec2(button * 2.2f, 0));
  ImGui::SameLine();
  ActionButton(state, ">", Action::kStepForward, "", ImVec2(button, 0));
  ImGui::SameLine();
  ActionButton(state, ">|", Action::kGoToEnd, "", ImVec2(button, 0));
  ImGui::EndDisabled();
  ImGui::SameLine();
  // The scrub bar spans what has arrived; the search's progress shows how much
  // more may come.
  ImGui::SetNextItemWidth(-1.0f);
  float t = static_cast<float>(clock.time_s());
  const float end = static_cast<float>(clock.available_duration_s());
  const std::string format =
      has_motion
          ? absl::StrFormat("%%.2f / %.2f s    frame %d / %d", end,
                            clock.current_frame(), clock.available_frames())
          : std::string("no motion");
  ImGui::BeginDisabled(!has_motion);
  if (ImGui::SliderFloat("##time", &t, 0.0f, std::max(end, 1e-3f),
                         format.c_str())) {
    clock.Scrub(t);
    clock.Pause();
  }
  ImGui::EndDisabled();

  // Second row: speed, loop, follow, and what the stream is doing.
  float speed = static_cast<float>(clock.speed());
  ImGui::SetNextItemWidth(button * 5.0f +
                          ImGui::GetStyle().ItemSpacing.x * 4.0f);
  if (ImGui::SliderFloat("##speed", &speed, -2.0f, 4.0f, "speed %.2fx"))
    clock.SetSpeed(speed);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("[ and ] halve and double; Ctrl+click to type");
  ImGui::SameLine();
  bool loop = clock.loop();
  if (ImGui::Checkbox("Loop", &loop)) clock.SetLoop(loop);
  ImGui::SameLine();
  ImGui::Checkbox("Follow", &state.view.follow);
  ImGui::SameLine();
  if (Driving(state)) {
    ImGui::TextColored(kColorWarn, "Driving: %d frames received",
                       stream.frames());
  } else if (stream.active()) {
    ImGui::ProgressBar(static_cast<float>(stream.progress()),
                       ImVec2(button * 3.0f, 0), "search");
    ImGui::SameLine();
    ImGui::TextColored(kColorWarn,
                       clock.buffering()
                           ? "Waiting for the search: %d frames so far"
                           : "Searching: %d frames received",
                       stream.frames());
  } else if (stream.phase() == StreamPhase::kComplete) {
    ImGui::TextColored(kColorMuted, "%d frames at %.0f Hz (%.2f s)",
                       stream.frames(), clock.frame_rate_hz(),
                       stream.motion().duration_s());
  } else if (stream.ended()) {
    ImGui::TextColored(kColorWarn, "Partial motion: %s",
                       std::string(stream.status().message()).c_str());
  } else {
    ImGui::TextColored(kColorMuted, "Draw a path, then Generate (G)");
  }
  ImGui::End();
}

}  // namespace motiongraph::client
