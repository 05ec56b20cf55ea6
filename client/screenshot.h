// Reading the rendered frame back for the headless mode: glReadPixels of the
// back buffer before the swap, written as PNG (png_writer.h), and the
// rectangles of the ImGui windows drawn this frame (for the sidecar's occlusion
// flags).
#ifndef MOTIONGRAPH_CLIENT_SCREENSHOT_H_
#define MOTIONGRAPH_CLIENT_SCREENSHOT_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/headless.h"

namespace motiongraph::client {

// Writes the current back buffer (fb_width x fb_height) to `png`. Call after
// drawing and before swapping. Internal if GL reports an error; DataLoss if the
// PNG cannot be written (the message names the file).
absl::Status CaptureFramebuffer(const std::string& png, int fb_width,
                                int fb_height);

// ImGui windows drawn this frame, in framebuffer pixels (window coordinates
// times `fb_scale`).
std::vector<ScreenRect> DrawnImGuiWindows(float fb_scale_x, float fb_scale_y);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_SCREENSHOT_H_
