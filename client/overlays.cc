// Overlays in the 3D view: connection banner, shader errors, notices, hints,
// HUD, help.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_format.h"
#include "client/app_drive.h"
#include "client/panels.h"
#include "client/ui_style.h"

namespace motiongraph::client {
namespace {

constexpr ImGuiWindowFlags kOverlayFlags =
    ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
    ImGuiWindowFlags_AlwaysAutoResize;

double NoticeLifetime(NoticeLevel level) {
  switch (level) {
    case NoticeLevel::kInfo:
      return 5.0;
    case NoticeLevel::kWarning:
      return 8.0;
    case NoticeLevel::kError:
      return 12.0;
  }
  return 5.0;
}

// The part of the view's top edge left of the metrics overlay: x of its centre
// and its width.
std::pair<float, float> FreeTopSpan(const UiLayout& layout) {
  const float right =
      layout.view_max.x - (layout.metrics_width > 0.0f
                               ? layout.metrics_width + 2.0f * layout.margin
                               : 0.0f);
  const float left = layout.view_min.x;
  if (right - left < 300.0f) {
    return {0.5f * (layout.view_min.x + layout.view_max.x),
            layout.view_max.x - left};
  }
  return {0.5f * (left + right), right - left};
}

void ConnectionBanner(AppState& state, const UiLayout& layout) {
  const AppState::Connection& c = state.connection;
  const bool rejected = c.status == ConnectionStatus::kRejected;
  if (c.status != ConnectionStatus::kUnreachable && !rejected) return;
  const auto [centre, span] = FreeTopSpan(layout);
  ImGui::SetNextWindowPos(ImVec2(centre, layout.view_min.y + layout.margin),
                          ImGuiCond_Always, ImVec2(0.5f, 0.0f));
  ImGui::SetNextWindowSizeConstraints(
      ImVec2(std::min(380.0f * state.render.ui_scale, span), 0),
      ImVec2(std::max(200.0f, span - 2.0f * layout.margin), FLT_MAX));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.60f, 0.11f, 0.10f, 0.96f));
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.80f, 0.25f, 0.22f, 1.0f));
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered,
                        ImVec4(0.90f, 0.35f, 0.30f, 1.0f));
  ImGui::Begin("##error_banner", nullptr, kOverlayFlags);
  ImGui::PushFont(LargeFont());
  ImGui::TextUnformatted(rejected ? "The server refused the connection"
                                  : "Cannot reach the server");
  ImGui::PopFont();
  ImGui::Text("%s", c.settings.address.c_str());
  ImGui::PushTextWrapPos(
      std::min(ImGui::GetFontSize() * 34.0f, span - 4.0f * layout.margin));
  ImGui::TextUnformatted(
      absl::StrFormat("%s: %s", absl::StatusCodeToString(c.last_error.code()),
                      c.last_error.message())
          .c_str());
  if (rejected) {
    ImGui::TextUnformatted(
        "Check the address, TLS settings and token in the Server panel.");
  } else {
    ImGui::TextUnformatted(
        "Is motiongraph-server running there? Start one with\n"
        "  motiongraph-server --listen 127.0.0.1:50051");
  }
  ImGui::PopTextWrapPos();
  if (ImGui::Button("Retry now"))
    state.pending_actions.push_back(Action::kReconnect);
  if (!rejected && c.auto_reconnect) {
    ImGui::SameLine();
    if (c.attempt_id != 0) {
      ImGui::TextUnformatted("retrying...");
    } else {
      ImGui::Text("retrying in %.0f s (attempt %d)",
                  std::max(0.0, std::ceil(c.next_check_s - state.now_s)),
                  c.failures + 1);
    }
  }
  ImGui::End();
  ImGui::PopStyleColor(3);
}

void ShaderErrorWindow(AppState& state, const UiLayout& layout) {
  if (state.render.shader_error.empty()) return;
  const float scale = state.render.ui_scale;
  ImGui::SetNextWindowPos(
      ImVec2(0.5f * (layout.view_min.x + layout.view_max.x),
             0.5f * (layout.view_min.y + layout.view_max.y)),
      ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(560.0f * scale, 0.0f));
  ImGui::PushStyleColor(ImGuiCol_TitleBgActive,
                        ImVec4(0.60f, 0.11f, 0.10f, 1.0f));
  ImGui::PushStyleColor(ImGuiCol_TitleBg, ImVec4(0.60f, 0.11f, 0.10f, 1.0f));
  ImGui::Begin("Shader error", nullptr,
               ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
  ImGui::TextWrapped("Parts of the scene are not drawn. Shaders load from %s",
                     state.render.shader_dir.c_str());
  ImGui::PushFont(MonoFont());
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextColored(kColorError, "%s", state.render.shader_error.c_str());
  ImGui::PopTextWrapPos();
  ImGui::PopFont();
  if (ImGui::Button("Reload shaders (F5)"))
    state.render.reload_requested = true;
  ImGui::End();
  ImGui::PopStyleColor(2);
}

// The hint line at the view's bottom left is drawn (an empty path, or
// connecting).
bool HintShown(const AppState& state) {
  return state.path.editor.display_points().empty() ||
         state.connection.status == ConnectionStatus::kConnecting;
}

void Notices(AppState& state, const UiLayout& layout) {
  while (!state.notices.empty() &&
         state.now_s - state.notices.front().time_s >
             NoticeLifetime(state.notices.front().level)) {
    state.notices.pop_front();
  }
  const float scale = state.render.ui_scale;
  // Above the hint's box when it is drawn (a wide notice covered it).
  float y = HintShown(state)
                ? layout.view_max.y - 3.0f * ImGui::GetTextLineHeight() -
                      12.0f * scale
                : layout.view_max.y - 12.0f * scale;
  int index = 0;
  for (auto it = state.notices.rbegin(); it != state.notices.rend();
       ++it, ++index) {
    const double age = state.now_s - it->time_s;
    const float alpha =
        static_cast<float>(std::clamp(NoticeLifetime(it->level) - age, 0.0,
                                      1.0));  // Fade in the last second.
    const ImVec4 color = it->level == NoticeLevel::kError     ? kColorError
                         : it->level == NoticeLevel::kWarning ? kColorWarn
                                                              : kColorOk;
    // In a short window the Metrics overlay reaches down to here: the notice
    // goes left of it rather than over it.
    float right = layout.view_max.x - 12.0f * scale;
    if (state.view.metrics_panel_bottom_y > 0.0f &&
        y - it->height_px < state.view.metrics_panel_bottom_y + 6.0f * scale) {
      right = state.view.metrics_panel_left_x - 6.0f * scale;
    }
    ImGui::SetNextWindowPos(ImVec2(right, y), ImGuiCond_Always,
                            ImVec2(1.0f, 1.0f));
    ImGui::SetNextWindowBgAlpha(0.9f * alpha);
    ImGui::PushStyleVar(ImGuiStyleVar_Alpha, alpha);
    const std::string name = absl::StrFormat("##notice%d", index);
    ImGui::Begin(name.c_str(), nullptr, kOverlayFlags);
    // Wrapped to what the view leaves left of `right` (it reached over the
    // sidebar in a narrow window), within 8-30 characters' width.
    ImGui::PushTextWrapPos(std::clamp(right - layout.view_min.x - 36.0f * scale,
                                      ImGui::GetFontSize() * 8.0f,
                                      ImGui::GetFontSize() * 30.0f));
    ImGui::TextColored(color, "%s",
                       it->level == NoticeLevel::kInfo ? "o" : "!");
    ImGui::SameLine();
    ImGui::TextUnformatted(it->text.c_str());
    ImGui::PopTextWrapPos();
    it->height_px = ImGui::GetWindowHeight();
    y -= it->height_px + 6.0f * scale;
    ImGui::End();
    ImGui::PopStyleVar();
  }
}

void Hint(const AppState& state, const UiLayout& layout) {
  if (!HintShown(state)) return;
  const bool connecting =
      state.connection.status == ConnectionStatus::kConnecting;
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const std::string text =
      connecting ? absl::StrFormat("Connecting to %s ...",
                                   state.connection.settings.address)
      : Driving(state)
          ? "W A S D or arrows steer  -  Shift runs  -  Space stops  -  "
            "Esc ends the drive"
          : "Drag on the floor with the left mouse button to draw a path  -  "
            "1-6: presets  -  F1: help";
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  const ImVec2 centre(0.5f * (layout.view_min.x + layout.view_max.x),
                      layout.view_max.y - 3.0f * ImGui::GetTextLineHeight());
  const ImVec2 p(centre.x - 0.5f * size.x, centre.y);
  draw->AddRectFilled(ImVec2(p.x - 10, p.y - 6),
                      ImVec2(p.x + size.x + 10, p.y + size.y + 6),
                      IM_COL32(20, 24, 30, 170), 6.0f);
  draw->AddText(p, IM_COL32(235, 238, 242, 255), text.c_str());
}

void Hud(const AppState& state, const UiLayout& layout) {
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  std::string text = absl::StrFormat("%.1f ms", state.render.frame_ms);
  if (state.view.follow) text += "  follow";
  if (state.playback.clock.buffering()) text += "  waiting for frames";
  if (state.playback.clock.speed() != 1.0) {
    text += absl::StrFormat("  %.2fx", state.playback.clock.speed());
  }
  const float pad = 8.0f * state.render.ui_scale;
  draw->AddText(ImVec2(layout.view_min.x + pad,
                       layout.view_max.y - pad - ImGui::GetTextLineHeight()),
                IM_COL32(40, 44, 52, 200), text.c_str());
}

}  // namespace

void DrawViewOverlays(AppState& state, const UiLayout& layout) {
  Hud(state, layout);
  Hint(state, layout);
  ConnectionBanner(state, layout);
  ShaderErrorWindow(state, layout);
  Notices(state, layout);
}

void DrawHelpOverlay(AppState& state, const UiLayout& layout) {
  if (!state.view.show_help) return;
  ImGui::SetNextWindowPos(
      ImVec2(0.5f * (layout.view_min.x + layout.view_max.x),
             0.5f * (layout.view_min.y + layout.view_max.y)),
      ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.94f);
  ImGui::SetNextWindowSizeConstraints(
      ImVec2(0, 0), ImVec2(FLT_MAX, layout.view_max.y - layout.view_min.y));
  ImGui::Begin("Keyboard and mouse", &state.view.show_help,
               ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  constexpr ImGuiTableFlags kTable =
      ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg;
  ImGui::TextColored(kColorMuted, "Mouse in the 3D view");
  if (ImGui::BeginTable("##mouse", 2, kTable)) {
    const char* rows[][2] = {
        {"Left drag", "Draw a new path on the floor"},
        {"Shift + left drag", "Extend the path from its end"},
        {"Right drag / Alt + left drag", "Orbit"},
        {"Middle drag / Shift + right drag", "Pan"},
        {"Wheel", "Zoom"}};
    for (const auto& row : rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row[0]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row[1]);
    }
    ImGui::EndTable();
  }
  ImGui::Spacing();
  ImGui::TextColored(kColorMuted, "Keys (when no text field has focus)");
  if (ImGui::BeginTable("##keys", 4, kTable)) {
    const auto shortcuts = Shortcuts();
    const std::size_t half = (shortcuts.size() + 1) / 2;
    for (std::size_t i = 0; i < half; ++i) {
      ImGui::TableNextRow();
      for (std::size_t k : {i, i + half}) {
        ImGui::TableNextColumn();
        if (k < shortcuts.size()) {
          ImGui::PushFont(MonoFont());
          ImGui::TextColored(kColorPath, "%s", shortcuts[k].keys);
          ImGui::PopFont();
        }
        ImGui::TableNextColumn();
        if (k < shortcuts.size()) ImGui::TextUnformatted(shortcuts[k].what);
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace motiongraph::client
