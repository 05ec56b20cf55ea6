// The ImGui panels: free functions taking the AppState (house style §5). They
// show state, edit settings in place, and queue Actions in
// state.pending_actions for anything with consequences (network, files,
// playback), which the controller applies after the UI pass.
//
// Layout (window coordinates, scaled with the UI): a menu bar on top, the
// sidebar (server, path, synthesis) on the left, the timeline at the bottom,
// and the 3D view in the rest, where the overlays (metrics, banners, notices,
// help) float.
#ifndef MOTIONGRAPH_CLIENT_PANELS_H_
#define MOTIONGRAPH_CLIENT_PANELS_H_

#include "client/app_state.h"
#include "imgui.h"

namespace motiongraph::client {

struct UiLayout {
  float menu_height = 0.0f;
  float sidebar_width = 0.0f;
  float timeline_height = 0.0f;
  ImVec2 display{0.0f, 0.0f};  // Window size.
  ImVec2 view_min{0.0f,
                  0.0f};  // The 3D view's rectangle in window coordinates.
  ImVec2 view_max{0.0f, 0.0f};
  float metrics_width =
      0.0f;  // The metrics overlay at the view's top right (0: hidden).
  float margin = 10.0f;  // Between overlays and the view's edges.
};

// Menu bar; returns its height (0 when the UI is hidden).
float DrawMainMenu(AppState& state);
// Computes the layout for this frame from the menu height and the display size.
UiLayout ComputeLayout(const AppState& state, float menu_height,
                       ImVec2 display);

void DrawSidebar(AppState& state, const UiLayout& layout);
void DrawConnectionPanel(AppState& state);
void DrawGraphsTable(AppState& state);
void DrawPathPanel(AppState& state);
void DrawSynthesisPanel(AppState& state);
void DrawMetricsPanel(AppState& state, const UiLayout& layout);
// One name/value row of the Metrics overlay's table (its value wrapped at
// spaces to the column; the tooltip on the name).
void MetricRow(const char* name, const std::string& value,
               const char* tooltip = nullptr);
void DrawTimeline(AppState& state, const UiLayout& layout);

// Overlays in the 3D view: connection/stream error banner, shader errors,
// notices, hints, HUD.
void DrawViewOverlays(AppState& state, const UiLayout& layout);
void DrawHelpOverlay(AppState& state, const UiLayout& layout);
void DrawFileDialog(AppState& state);

// A button that queues `action`, disabled (with the reason as tooltip) when
// `blocked` is set.
bool ActionButton(AppState& state, const char* label, Action action,
                  const char* blocked = "", ImVec2 size = ImVec2(0, 0));
// A small "(?)" marker with a tooltip.
void HelpMarker(const char* text);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_PANELS_H_
