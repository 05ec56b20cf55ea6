// The key table.
#include "client/shortcuts.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace motiongraph::client {
namespace {

constexpr Shortcut kTable[] = {
    {Action::kGenerate, GLFW_KEY_G, 0, "G", "Generate motion along the path"},
    {Action::kGenerate, GLFW_KEY_ENTER, kModCtrl, "Ctrl+Enter",
     "Generate (alternative)"},
    {Action::kRandomWalk, GLFW_KEY_W, 0, "W", "Random walk through the graph"},
    {Action::kDrive, GLFW_KEY_D, kModCtrl, "Ctrl+D",
     "Drive: steer with W A S D / arrows (Shift runs, Space stops) or a "
     "gamepad"},
    {Action::kCancel, GLFW_KEY_ESCAPE, 0, "Esc",
     "Cancel the search / end the drive / close overlays"},
    {Action::kPlayPause, GLFW_KEY_SPACE, 0, "Space", "Play / pause"},
    {Action::kStepBack, GLFW_KEY_LEFT, 0, "Left", "Previous frame"},
    {Action::kStepForward, GLFW_KEY_RIGHT, 0, "Right", "Next frame"},
    {Action::kJumpBack, GLFW_KEY_LEFT, kModShift, "Shift+Left",
     "One second back"},
    {Action::kJumpForward, GLFW_KEY_RIGHT, kModShift, "Shift+Right",
     "One second forward"},
    {Action::kRestart, GLFW_KEY_HOME, 0, "Home", "Go to the first frame"},
    {Action::kGoToEnd, GLFW_KEY_END, 0, "End", "Go to the last frame received"},
    {Action::kToggleLoop, GLFW_KEY_L, 0, "L", "Loop on / off"},
    {Action::kSlower, GLFW_KEY_LEFT_BRACKET, 0, "[", "Slower playback"},
    {Action::kFaster, GLFW_KEY_RIGHT_BRACKET, 0, "]", "Faster playback"},
    {Action::kToggleFollow, GLFW_KEY_F, 0, "F", "Follow the character"},
    {Action::kFramePath, GLFW_KEY_C, 0, "C", "Centre the camera on the path"},
    {Action::kUndo, GLFW_KEY_Z, kModCtrl, "Ctrl+Z", "Undo path edit"},
    {Action::kRedo, GLFW_KEY_Z, kModCtrl | kModShift, "Ctrl+Shift+Z",
     "Redo path edit"},
    {Action::kRedo, GLFW_KEY_Y, kModCtrl, "Ctrl+Y", "Redo (alternative)"},
    {Action::kClearPath, GLFW_KEY_DELETE, 0, "Delete", "Clear the path"},
    {Action::kClearPath, GLFW_KEY_BACKSPACE, 0, "Backspace",
     "Clear the path (alternative)"},
    {Action::kPresetCircle, GLFW_KEY_1, 0, "1", "Preset: circle"},
    {Action::kPresetLine, GLFW_KEY_2, 0, "2", "Preset: line"},
    {Action::kPresetFigureEight, GLFW_KEY_3, 0, "3", "Preset: figure eight"},
    {Action::kPresetZigzag, GLFW_KEY_4, 0, "4", "Preset: zigzag"},
    {Action::kPresetSpiral, GLFW_KEY_5, 0, "5", "Preset: spiral"},
    {Action::kPresetHexagon, GLFW_KEY_6, 0, "6", "Preset: hexagon"},
    {Action::kOpenPath, GLFW_KEY_O, kModCtrl, "Ctrl+O",
     "Open a path file (.json, .csv)"},
    {Action::kSavePath, GLFW_KEY_S, kModCtrl, "Ctrl+S", "Save the path"},
    {Action::kExportMotion, GLFW_KEY_E, kModCtrl, "Ctrl+E",
     "Export motion (.bvh, .json)"},
    {Action::kReconnect, GLFW_KEY_R, kModCtrl, "Ctrl+R",
     "Reconnect to the server"},
    {Action::kToggleUi, GLFW_KEY_TAB, 0, "Tab", "Hide / show the panels"},
    {Action::kToggleMetrics, GLFW_KEY_M, 0, "M", "Show / hide the metrics"},
    {Action::kToggleHelp, GLFW_KEY_F1, 0, "F1", "This help"},
    {Action::kToggleHelp, GLFW_KEY_SLASH, kModShift, "?",
     "This help (alternative)"},
    {Action::kReloadShaders, GLFW_KEY_F5, 0, "F5", "Reload shaders from disk"},
    {Action::kQuit, GLFW_KEY_Q, kModCtrl, "Ctrl+Q", "Quit"},
};

}  // namespace

std::span<const Shortcut> Shortcuts() { return kTable; }

const char* ShortcutLabel(Action action) {
  for (const Shortcut& s : kTable) {
    if (s.action == action) return s.keys;
  }
  return "";
}

}  // namespace motiongraph::client
