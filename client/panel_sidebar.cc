// Menu bar, layout, the sidebar and its server section.
#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/str_format.h"
#include "client/app_controller.h"
#include "client/app_drive.h"
#include "client/drive_ui.h"
#include "client/panels.h"
#include "client/ui_style.h"
#include "imgui_stdlib.h"

namespace motiongraph::client {
namespace {

void MenuAction(AppState& state, const char* label, Action action,
                bool enabled = true, bool selected = false) {
  if (ImGui::MenuItem(label, ShortcutLabel(action), selected, enabled)) {
    state.pending_actions.push_back(action);
  }
}

ImVec4 StatusColor(ConnectionStatus status) {
  switch (status) {
    case ConnectionStatus::kConnected:
      return kColorOk;
    case ConnectionStatus::kConnecting:
      return kColorWarn;
    case ConnectionStatus::kUnreachable:
    case ConnectionStatus::kRejected:
      return kColorError;
    case ConnectionStatus::kDisconnected:
      break;
  }
  return kColorMuted;
}

void StatusDot(ImVec4 color) {
  const float r = 0.3f * ImGui::GetTextLineHeight();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::GetWindowDrawList()->AddCircleFilled(
      ImVec2(p.x + r + 1, p.y + 0.5f * ImGui::GetTextLineHeight() + 1), r,
      ImGui::ColorConvertFloat4ToU32(color));
  ImGui::Dummy(ImVec2(2 * r + 4, ImGui::GetTextLineHeight()));
  ImGui::SameLine();
}

}  // namespace

bool ActionButton(AppState& state, const char* label, Action action,
                  const char* blocked, ImVec2 size) {
  const bool disabled = blocked != nullptr && blocked[0] != '\0';
  ImGui::BeginDisabled(disabled);
  const bool clicked = ImGui::Button(label, size);
  ImGui::EndDisabled();
  if (clicked) state.pending_actions.push_back(action);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    const char* keys = ShortcutLabel(action);
    if (disabled) {
      ImGui::SetTooltip("%s", blocked);
    } else if (keys[0] != '\0') {
      ImGui::SetTooltip("Shortcut: %s", keys);
    }
  }
  return clicked;
}

void HelpMarker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

float DrawMainMenu(AppState& state) {
  if (!state.view.show_ui || !ImGui::BeginMainMenuBar()) return 0.0f;
  const bool has_motion = state.synthesis.stream.frames() > 0;
  if (ImGui::BeginMenu("File")) {
    MenuAction(state, "Open path...", Action::kOpenPath);
    MenuAction(state, "Save path...", Action::kSavePath,
               state.path.editor.IsValid());
    MenuAction(state, "Export motion...", Action::kExportMotion, has_motion);
    ImGui::Separator();
    MenuAction(state, "Quit", Action::kQuit);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    MenuAction(state, "Undo", Action::kUndo, state.path.editor.CanUndo());
    MenuAction(state, "Redo", Action::kRedo, state.path.editor.CanRedo());
    MenuAction(state, "Clear path", Action::kClearPath,
               !state.path.editor.points().empty());
    ImGui::Separator();
    MenuAction(state, "Circle", Action::kPresetCircle);
    MenuAction(state, "Line", Action::kPresetLine);
    MenuAction(state, "Figure eight", Action::kPresetFigureEight);
    MenuAction(state, "Zigzag", Action::kPresetZigzag);
    MenuAction(state, "Spiral", Action::kPresetSpiral);
    MenuAction(state, "Hexagon", Action::kPresetHexagon);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Motion")) {
    MenuAction(state, "Generate", Action::kGenerate,
               GenerateBlockedReason(state).empty());
    MenuAction(state, "Random walk", Action::kRandomWalk,
               RandomWalkBlockedReason(state).empty());
    MenuAction(state, Driving(state) ? "Stop driving" : "Cancel search",
               Action::kCancel, state.synthesis.stream.active());
    ImGui::Separator();
    MenuAction(state, "Play / pause", Action::kPlayPause, has_motion);
    MenuAction(state, "Loop", Action::kToggleLoop, true,
               state.playback.clock.loop());
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    MenuAction(state, "Follow character", Action::kToggleFollow, true,
               state.view.follow);
    MenuAction(state, "Centre on path", Action::kFramePath);
    MenuAction(state, "Metrics", Action::kToggleMetrics, true,
               state.view.show_metrics);
    ImGui::MenuItem("Path", nullptr, &state.view.show_path);
    ImGui::MenuItem("Trail", nullptr, &state.view.show_trail);
    ImGui::MenuItem("Shadows", nullptr, &state.view.show_shadows);
    ImGui::MenuItem("Foot contacts", nullptr, &state.view.show_contacts);
    ImGui::Separator();
    MenuAction(state, "Hide panels", Action::kToggleUi);
    MenuAction(state, "Reload shaders", Action::kReloadShaders);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    MenuAction(state, "Keyboard and mouse", Action::kToggleHelp, true,
               state.view.show_help);
    ImGui::EndMenu();
  }
  // Connection state at the right end of the bar.
  const AppState::Connection& c = state.connection;
  std::string label = absl::StrFormat("%s  %s", ConnectionStatusName(c.status),
                                      c.settings.address);
  if (c.status == ConnectionStatus::kConnected) {
    label += absl::StrFormat("  %.0f ms", c.round_trip_ms);
  }
  const float width =
      ImGui::CalcTextSize(label.c_str()).x + ImGui::GetTextLineHeight() + 16.0f;
  ImGui::SetCursorPosX(ImGui::GetWindowWidth() - width);
  StatusDot(StatusColor(c.status));
  ImGui::TextUnformatted(label.c_str());
  const float height = ImGui::GetWindowSize().y;
  ImGui::EndMainMenuBar();
  return height;
}

UiLayout ComputeLayout(const AppState& state, float menu_height,
                       ImVec2 display) {
  UiLayout layout;
  layout.display = display;
  layout.menu_height = menu_height;
  if (state.view.show_ui) {
    const float scale = state.render.ui_scale;
    layout.sidebar_width =
        std::min(std::round(330.0f * scale), 0.45f * display.x);
    layout.timeline_height =
        std::round(ImGui::GetFrameHeightWithSpacing() * 2.0f +
                   ImGui::GetStyle().WindowPadding.y * 2.0f);
  }
  layout.margin = std::round(10.0f * state.render.ui_scale);
  if (state.view.show_metrics)
    // Never more than half the 3D view: a small window keeps its scene.
    layout.metrics_width =
        std::min(std::round(330.0f * state.render.ui_scale),
                 0.5f * std::max(0.0f, display.x - layout.sidebar_width));
  layout.view_min = ImVec2(layout.sidebar_width, menu_height);
  layout.view_max =
      ImVec2(display.x,
             std::max(menu_height + 1.0f, display.y - layout.timeline_height));
  return layout;
}

void DrawSidebar(AppState& state, const UiLayout& layout) {
  if (!state.view.show_ui) return;
  ImGui::SetNextWindowPos(ImVec2(0, layout.menu_height));
  ImGui::SetNextWindowSize(
      ImVec2(layout.sidebar_width, layout.display.y - layout.menu_height));
  constexpr ImGuiWindowFlags kFlags =
      ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
      ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::Begin("##sidebar", nullptr, kFlags);
  if (ImGui::CollapsingHeader("Server", ImGuiTreeNodeFlags_DefaultOpen)) {
    DrawConnectionPanel(state);
  }
  if (ImGui::CollapsingHeader("Path", ImGuiTreeNodeFlags_DefaultOpen))
    DrawPathPanel(state);
  if (ImGui::CollapsingHeader("Synthesis", ImGuiTreeNodeFlags_DefaultOpen)) {
    DrawSynthesisPanel(state);
  }
  DrawDrivePanel(state);
  ImGui::End();
}

void DrawConnectionPanel(AppState& state) {
  AppState::Connection& c = state.connection;
  StatusDot(StatusColor(c.status));
  ImGui::Text("%s", ConnectionStatusName(c.status));
  if (c.status == ConnectionStatus::kConnected) {
    ImGui::SameLine();
    ImGui::TextColored(kColorMuted, "%zu graph%s, %.0f ms", c.graphs.size(),
                       c.graphs.size() == 1 ? "" : "s", c.round_trip_ms);
  }
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("Connect").x -
                          2 * ImGui::GetStyle().FramePadding.x -
                          ImGui::GetStyle().ItemSpacing.x);
  const bool enter =
      ImGui::InputTextWithHint("##address", "host:port", &c.edit.address,
                               ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("Connect") || enter)
    state.pending_actions.push_back(Action::kReconnect);
  if (ImGui::TreeNode("TLS and token")) {
    ImGui::Checkbox("TLS", &c.edit.use_tls);
    ImGui::BeginDisabled(!c.edit.use_tls);
    ImGui::InputTextWithHint("CA file", "system roots", &c.edit.tls_ca_file);
    ImGui::InputTextWithHint("Server name", "from the address",
                             &c.edit.tls_server_name);
    ImGui::EndDisabled();
    ImGui::InputTextWithHint("Token", "none", &c.edit.token,
                             ImGuiInputTextFlags_Password);
    HelpMarker(
        "Sent as 'authorization: Bearer <token>' with every call. Edits apply "
        "on Connect.");
    ImGui::Checkbox("Reconnect automatically", &c.auto_reconnect);
    ImGui::TreePop();
  }
  if (!c.last_error.ok()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(
        c.status == ConnectionStatus::kConnected ? kColorWarn : kColorError,
        "%s: %s", absl::StatusCodeToString(c.last_error.code()).c_str(),
        std::string(c.last_error.message()).c_str());
    ImGui::PopTextWrapPos();
    if (c.status == ConnectionStatus::kUnreachable && c.auto_reconnect &&
        c.attempt_id == 0) {
      ImGui::TextColored(
          kColorMuted, "Retrying in %.0f s",
          std::max(0.0, std::ceil(c.next_check_s - state.now_s)));
      ImGui::SameLine();
    }
    if (c.status != ConnectionStatus::kConnected &&
        ImGui::SmallButton("Retry now")) {
      state.pending_actions.push_back(Action::kReconnect);
    }
  }
  DrawGraphsTable(state);
}

void DrawGraphsTable(AppState& state) {
  const auto& graphs = state.connection.graphs;
  if (graphs.empty()) {
    if (state.connection.status == ConnectionStatus::kConnected) {
      ImGui::TextColored(kColorWarn,
                         "The server lists no graphs yet (still loading?)");
    }
    return;
  }
  ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (!ImGui::TreeNode("graphs", "Graphs (%zu)", graphs.size())) return;
  constexpr ImGuiTableFlags kFlags = ImGuiTableFlags_RowBg |
                                     ImGuiTableFlags_BordersInnerV |
                                     ImGuiTableFlags_SizingStretchProp;
  if (ImGui::BeginTable("##graphs", 4, kFlags)) {
    ImGui::TableSetupColumn("Name");
    ImGui::TableSetupColumn("Nodes");
    ImGui::TableSetupColumn("Trans.");
    ImGui::TableSetupColumn("Kept");
    ImGui::TableHeadersRow();
    const std::string selected = EffectiveGraph(state);
    for (const auto& g : graphs) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      if (ImGui::Selectable(g.name().c_str(), g.name() == selected,
                            ImGuiSelectableFlags_SpanAllColumns)) {
        state.synthesis.graph = g.name();
      }
      if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "skeleton %s, %d joints, %d clips, %d frames at %.0f Hz\n%s",
            g.skeleton_name().c_str(), g.joints(), g.clips(),
            g.database_frames(), g.frame_rate_hz(), g.build_info().c_str());
      }
      ImGui::TableNextColumn();
      ImGui::Text("%d", g.nodes());
      ImGui::TableNextColumn();
      ImGui::Text("%d", g.transitions());
      ImGui::TableNextColumn();
      ImGui::Text("%.0f%%", 100.0 * g.frames_kept_fraction());
    }
    ImGui::EndTable();
  }
  ImGui::TreePop();
}

}  // namespace motiongraph::client
