// The headless mode (--screenshot): drive the app without a person, decide when
// the frame worth capturing has been drawn, and describe it for tests (the JSON
// sidecar). GL-free; the pixels themselves are read by CaptureFramebuffer
// (screenshot.h).
//
// Sequence: wait for the connection; once graphs are listed, start the
// synthesis (or random walk); play with a fixed 1/60 s step per rendered frame;
// capture after `frames` played frames (frames held while waiting for the
// search do not count), or after the motion ended, or on error. If the server
// cannot be reached the error banner is drawn for a few frames and then
// captured, with kExitUnreachable.
#ifndef MOTIONGRAPH_CLIENT_HEADLESS_H_
#define MOTIONGRAPH_CLIENT_HEADLESS_H_

#include <string>
#include <vector>

#include "client/app_state.h"
#include "client/network.h"
#include "client/scene.h"

namespace motiongraph::client {

struct HeadlessPlan {
  int frames = 180;
  bool random_walk = false;
  // Drive (AppState::Drive::script holds the keys) instead of synthesizing.
  bool drive = false;
  bool wait_summary = false;
  double timeout_s = 60.0;
};

class HeadlessDirector {
 public:
  static constexpr double kFrameStepS = 1.0 / 60.0;
  // Frames drawn with an error showing before it is captured (windows settle
  // their size).
  static constexpr int kErrorFrames = 4;

  HeadlessDirector(HeadlessPlan plan, double start_s)
      : plan_(plan), start_s_(start_s) {}

  // Called once per frame after the network events were applied. Returns true
  // when the frame about to be drawn is the one to capture; exit_code() then
  // says how the run went.
  bool BeforeFrame(AppState& state, NetworkPort& net);
  int exit_code() const { return exit_code_; }
  bool done() const { return done_; }

 private:
  bool Finish(int exit_code, int settle_frames);
  HeadlessPlan plan_;
  double start_s_;
  bool started_ = false;
  int played_ = 0;
  int settle_ = -1;  // Frames left before capturing (when >= 0).
  int exit_code_ = 0;
  bool done_ = false;
};

// A rectangle in framebuffer pixels (origin top-left).
struct ScreenRect {
  std::string name;
  float x = 0, y = 0, width = 0, height = 0;
};

// Contact joints planted at the frame `blend` shows (ContactMaskAt).
int PlantedAt(const StreamAssembler& stream, const FrameBlend& blend);

// The sidecar: framebuffer size, viewport, app state summary, exit code, UI
// windows, the received frames with a planted contact joint
// (`contact_frames`) and the joints planted at the shown frame
// (`planted_now`), and the screen positions of the path, played trail,
// skeleton and contact-ring samples, each flagged visible when it lies in
// the viewport and under no UI window.
std::string SidecarJson(const AppState& state, const SceneFrame& frame,
                        int fb_width, int fb_height,
                        const std::vector<ScreenRect>& windows, int exit_code);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_HEADLESS_H_
