// The path and synthesis sections of the sidebar.
#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/app_controller.h"
#include "client/app_drive.h"
#include "client/panels.h"
#include "client/ui_style.h"

namespace motiongraph::client {
namespace {

constexpr Action kPresetActions[kNumPathPresets] = {
    Action::kPresetCircle, Action::kPresetLine,   Action::kPresetFigureEight,
    Action::kPresetZigzag, Action::kPresetSpiral, Action::kPresetHexagon};

// The stream's state in one line (StreamStatusLine wraps it).
void StreamStatusText(const AppState& state) {
  const StreamAssembler& stream = state.synthesis.stream;
  const bool drive = state.drive.stream_id != 0 &&
                     state.drive.stream_id == state.synthesis.stream_id;
  const char* what = drive                         ? "Drive"
                     : state.synthesis.random_walk ? "Random walk"
                                                   : "Path synthesis";
  switch (stream.phase()) {
    case StreamPhase::kIdle:
      ImGui::TextColored(kColorMuted, "No motion yet");
      return;
    case StreamPhase::kWaitingHeader:
      ImGui::TextColored(kColorWarn, "%s: waiting for the server...", what);
      return;
    case StreamPhase::kStreaming:
      ImGui::TextColored(kColorWarn, "%s: %s, %d frames so far", what,
                         drive ? "live" : "searching", stream.frames());
      return;
    case StreamPhase::kComplete:
      ImGui::TextColored(kColorOk, "%s: complete, %d frames (%.1f s)", what,
                         stream.frames(), stream.motion().duration_s());
      return;
    case StreamPhase::kIncomplete:
    case StreamPhase::kFailed:
      break;
  }
  ImGui::TextColored(
      stream.phase() == StreamPhase::kFailed ? kColorError : kColorWarn,
      "%s %s: %s", what, StreamPhaseName(stream.phase()),
      std::string(stream.status().message()).c_str());
}

void StreamStatusLine(const AppState& state) {
  // Wrapped at the sidebar's edge ("... 1617 frames (53.9 s)" was cut).
  ImGui::PushTextWrapPos(0.0f);
  StreamStatusText(state);
  ImGui::PopTextWrapPos();
}

// The selected graph's summary, or null before the list arrives.
const v1::GraphSummary* SelectedGraph(const AppState& state) {
  const std::string graph = EffectiveGraph(state);
  for (const auto& g : state.connection.graphs) {
    if (g.name() == graph) return &g;
  }
  return nullptr;
}

// "Strokes as": the kind new strokes ask for, among the graph's labels, and
// what the path asks for where when it asks for more than one.
void DrawStrokeKind(AppState& state) {
  AppState::PathPanel& p = state.path;
  const v1::GraphSummary* summary = SelectedGraph(state);
  if (summary == nullptr || summary->labels().empty()) return;
  bool known = p.stroke_kind.empty();
  for (const std::string& l : summary->labels()) known |= l == p.stroke_kind;
  if (!known) p.stroke_kind.clear();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.4f);
  if (ImGui::BeginCombo("Strokes as", p.stroke_kind.empty()
                                          ? "(Motion)"
                                          : p.stroke_kind.c_str())) {
    if (ImGui::Selectable("(Motion)", p.stroke_kind.empty()))
      p.stroke_kind.clear();
    for (const std::string& l : summary->labels()) {
      if (l.empty()) continue;
      if (ImGui::Selectable(l.c_str(), l == p.stroke_kind)) p.stroke_kind = l;
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!p.editor.IsValid());
  if (ImGui::SmallButton("All")) p.editor.SetAllKinds(p.stroke_kind);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Make the whole path ask for this kind (Undo undoes it)");
  HelpMarker(
      "The kind of motion the strokes you draw next ask for. Draw one part, "
      "pick another kind, then Shift+drag to extend the path: it walks here "
      "and runs there (the path is coloured by kind). \"(Motion)\" leaves "
      "the strokes to the Motion setting below; All gives the whole path "
      "this kind.");
  // Metres asked of each kind, in path order, when there are several.
  const std::vector<std::string> kinds = PathKinds(state);
  const auto& points = p.editor.points();
  std::vector<std::pair<std::string, double>> parts;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const double m = glm::distance(points[i], points[i + 1]);
    if (parts.empty() || parts.back().first != kinds[i])
      parts.emplace_back(kinds[i], 0.0);
    parts.back().second += m;
  }
  if (parts.size() > 1) {
    std::string text;
    for (const auto& [kind, metres] : parts)
      absl::StrAppendFormat(&text, "%s%s %.1f m", text.empty() ? "" : ", ",
                            kind, metres);
    ImGui::TextWrapped("Asks for: %s", text.c_str());
    // A change of kind the graph has no way to make is played as the first
    // kind on: say so before Generate.
    for (std::size_t i = 1; i < parts.size(); ++i) {
      for (const auto& k : summary->kind_reach()) {
        if (k.from() == parts[i - 1].first && k.to() == parts[i].first &&
            !k.reachable()) {
          ImGui::PushStyleColor(ImGuiCol_Text, kColorWarn);
          ImGui::TextWrapped(
              "%s has no way from %s to %s: that part will "
              "play %s",
              summary->name().c_str(), k.from().c_str(), k.to().c_str(),
              k.from().c_str());
          ImGui::PopStyleColor();
        }
      }
    }
  }
}

}  // namespace

void DrawPathPanel(AppState& state) {
  AppState::PathPanel& p = state.path;
  const PathEditor& editor = p.editor;
  if (editor.points().empty()) {
    ImGui::TextColored(kColorMuted, "Empty: drag on the floor to draw");
  } else {
    ImGui::Text("%zu points, %.2f m", editor.points().size(),
                editor.length_m());
    ImGui::SameLine();
    ImGui::TextColored(kColorMuted, "(drawn every %.0f cm)",
                       100.0 * editor.spacing_m());
  }
  HelpMarker(
      "Left-drag on the floor draws a new path; Shift+left-drag extends the "
      "current one. "
      "Points are placed at a fixed spacing behind the cursor (seed Algorithm "
      "1), which smooths "
      "the stroke.");
  ActionButton(state, "Undo", Action::kUndo,
               editor.CanUndo() ? "" : "Nothing to undo");
  ImGui::SameLine();
  ActionButton(state, "Redo", Action::kRedo,
               editor.CanRedo() ? "" : "Nothing to redo");
  ImGui::SameLine();
  ActionButton(state, "Clear", Action::kClearPath,
               editor.points().empty() ? "Already empty" : "");
  ImGui::SameLine();
  ActionButton(state, "Open...", Action::kOpenPath);
  ImGui::SameLine();
  ActionButton(state, "Save...", Action::kSavePath,
               editor.IsValid() ? "" : "Draw a path first");

  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
  if (ImGui::BeginCombo("##preset", PathPresetName(p.preset))) {
    for (int i = 0; i < kNumPathPresets; ++i) {
      const auto preset = static_cast<PathPreset>(i);
      if (ImGui::Selectable(PathPresetName(preset), preset == p.preset)) {
        state.pending_actions.push_back(kPresetActions[i]);
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Key %d", i + 1);
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.55f);
  float& size = p.preset_size_m[static_cast<int>(p.preset)];
  if (!(size > 0.0f)) size = static_cast<float>(DefaultPresetSize(p.preset));
  ImGui::SliderFloat("##size", &size, 0.5f, 12.0f, "size %.1f m");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "Radius, length or lobe radius; Apply to redraw. Turns tighter than ~4 "
        "m "
        "radius are hard for walking motion.");
  }
  ImGui::SameLine();
  ActionButton(state, "Apply", kPresetActions[static_cast<int>(p.preset)]);
  DrawStrokeKind(state);
}

void DrawSynthesisPanel(AppState& state) {
  AppState::Synthesis& s = state.synthesis;
  const auto& graphs = state.connection.graphs;
  const std::string graph = EffectiveGraph(state);
  if (ImGui::BeginCombo("Graph", graph.empty() ? "(none)" : graph.c_str())) {
    for (const auto& g : graphs) {
      if (ImGui::Selectable(g.name().c_str(), g.name() == graph))
        s.graph = g.name();
    }
    ImGui::EndCombo();
  }
  // Motion kinds: the selected graph's labels (a graph without them has none
  // to choose; a kind the graph lacks falls back to any).
  const v1::GraphSummary* summary = SelectedGraph(state);
  bool has_kind = false;
  if (summary != nullptr) {
    for (const std::string& l : summary->labels())
      has_kind |= l == s.motion_kind;
  }
  if (!has_kind) s.motion_kind.clear();
  if (ImGui::BeginCombo(
          "Motion", s.motion_kind.empty() ? "any" : s.motion_kind.c_str())) {
    if (ImGui::Selectable("any", s.motion_kind.empty())) s.motion_kind.clear();
    if (summary != nullptr) {
      for (const std::string& l : summary->labels()) {
        if (l.empty()) continue;
        if (ImGui::Selectable(l.c_str(), l == s.motion_kind)) s.motion_kind = l;
      }
    }
    ImGui::EndCombo();
  }
  HelpMarker(
      "Keep the walk to clips of one kind (the graph's labels), or use any. "
      "Parts of the path drawn with \"Strokes as\" a kind ask for that kind "
      "instead.");
  namespace sp = search_parameters;
  // The sliders leave room for the longest label and its help marker, which
  // the default item width clipped at the panel's edge.
  const float label_width = ImGui::CalcTextSize("First horizon (?)").x +
                            2.0f * ImGui::GetStyle().ItemInnerSpacing.x;
  auto slider = [label_width](const char* label, float* value,
                              const NumericParameter& p, const char* format,
                              ImGuiSliderFlags flags = 0) {
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - label_width);
    ImGui::SliderFloat(label, value, static_cast<float>(p.min),
                       static_cast<float>(p.max), format, flags);
  };
  slider("Horizon", &s.horizon_s, sp::kHorizon, "%.2f s");
  HelpMarker(
      "Search depth n of the incremental branch and bound: how far ahead each "
      "search looks.");
  slider("First horizon", &s.first_horizon_s, sp::kFirstHorizon, "%.2f s");
  HelpMarker(
      "How far the first search looks (at most the horizon). The first frames "
      "wait for it, and it tries every clip as the start, so a shorter one "
      "shows motion sooner.");
  slider("Keep ratio", &s.keep_ratio, sp::kKeepRatio, "%.2f");
  HelpMarker(
      "Share m of each horizon's best walk that is committed before searching "
      "again.");
  slider("Cost-to-go", &s.cost_to_go_s, sp::kCostToGo, "%.2f s");
  HelpMarker(
      "0 is Kovar's objective. Above 0, each horizon's walk is also charged "
      "the deviation it ends with, held this long: walks end on the path, "
      "which helps figure-eights and long lines, at 1.5-3x the search time.");
  ImGui::Checkbox("Clean feet", &s.cleanup);
  HelpMarker(
      "Footskate cleanup on the server: planted feet keep one position per "
      "contact (two-bone IK on the legs; the root moves when a foot is out of "
      "reach). The stream runs about 0.13 s of motion behind the search.");
  ImGui::Checkbox("Inertialized transitions", &s.inertialized);
  HelpMarker(
      "Off: Kovar's linear blend. On: the motion switches to the next clip at "
      "once and the pose offset decays to zero over the transition window.");
  if (ImGui::TreeNode("Halting and spacing")) {
    slider("Halt radius", &s.halt_radius_m, sp::kHaltRadius, "%.2f m",
           ImGuiSliderFlags_Logarithmic);
    HelpMarker("The walk stops within this distance of the path's end...");
    slider("Min. covered", &s.halt_min_fraction, sp::kHaltMinFraction, "%.2f");
    HelpMarker("... after covering at least this share of the path.");
    slider("Path spacing", &s.path_spacing_m, sp::kPathSpacing, "%.3f m",
           ImGuiSliderFlags_Logarithmic);
    HelpMarker("Resampling step of the path on the server (seed Algorithm 2).");
    if (ImGui::SmallButton("Defaults")) {
      const AppState::Synthesis defaults;
      s.horizon_s = defaults.horizon_s;
      s.first_horizon_s = defaults.first_horizon_s;
      s.keep_ratio = defaults.keep_ratio;
      s.halt_radius_m = defaults.halt_radius_m;
      s.halt_min_fraction = defaults.halt_min_fraction;
      s.cost_to_go_s = defaults.cost_to_go_s;
      s.path_spacing_m = defaults.path_spacing_m;
    }
    ImGui::TreePop();
  }
  const float full = ImGui::GetContentRegionAvail().x;
  const std::string blocked = GenerateBlockedReason(state);
  const int colours = blocked.empty() ? 2 : 0;
  if (colours > 0) {
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.20f, 0.38f, 0.72f, 1.0f));
    ImGui::PushStyleColor(ImGuiCol_ButtonHovered,
                          ImVec4(0.26f, 0.46f, 0.85f, 1.0f));
  }
  // A drive owns the stream while it runs: it is stopped from the Drive
  // section, and Generate replaces it with a search (it does not cancel it
  // from here), so no Cancel button or progress bar belongs to it.
  const bool driving = Driving(state);
  const bool searching = s.stream.active() && !driving;
  ActionButton(state, "Generate", Action::kGenerate, blocked.c_str(),
               ImVec2(searching ? full * 0.62f : full, 0));
  ImGui::PopStyleColor(colours);
  if (searching) {
    ImGui::SameLine();
    ActionButton(state, "Cancel", Action::kCancel, "", ImVec2(-1, 0));
  }
  if (driving) {
    ImGui::TextColored(kColorMuted, "Driving: Stop it in the Drive section");
  } else if (s.stream.phase() != StreamPhase::kIdle &&
             state.drive.stream_id != s.stream_id) {
    // (A drive that ended has no search progress: its line below says how
    // it ended.)
    // A walk that reached the end halts within the halt radius of it, short
    // of the path's length: complete is 100% (it showed 99%).
    const bool reached = s.stream.phase() == StreamPhase::kComplete &&
                         s.stream.summary() &&
                         OutcomeFollowed(*s.stream.summary());
    const double progress = reached ? 1.0 : s.stream.progress();
    const std::string overlay =
        s.random_walk
            ? absl::StrFormat("%.0f%%  %d frames", 100.0 * progress,
                              s.stream.frames())
            : absl::StrFormat("%.0f%%  %.1f / %.1f m", 100.0 * progress,
                              s.stream.arc_length_m(),
                              s.stream.header().path_length_m());
    ImGui::ProgressBar(static_cast<float>(progress), ImVec2(-1, 0),
                       overlay.c_str());
  }
  StreamStatusLine(state);

  ImGui::Spacing();
  ImGui::TextColored(kColorMuted, "Random walk");
  ImGui::Separator();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  ImGui::SliderFloat("##seconds", &s.walk_seconds, 1.0f, 60.0f, "%.0f s");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.55f);
  ImGui::InputInt("##seed", &s.seed);
  ImGui::SameLine();
  if (ImGui::Button("Dice"))
    s.seed = static_cast<int>(std::random_device()() & 0x7fffffff);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A new seed (same seed, same walk)");
  ActionButton(state, "Random walk", Action::kRandomWalk,
               RandomWalkBlockedReason(state).c_str(),
               ImVec2(full * 0.5f - 4, 0));
  ImGui::SameLine();
  ActionButton(state, "Export motion...", Action::kExportMotion,
               s.stream.frames() > 0 ? "" : "Generate first", ImVec2(-1, 0));
}

}  // namespace motiongraph::client
