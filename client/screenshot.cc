// Framebuffer capture to PNG and the list of drawn ImGui windows.
#include "client/screenshot.h"

#include <epoxy/gl.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/png_writer.h"
#include "imgui.h"
#include "imgui_internal.h"

namespace motiongraph::client {

absl::Status CaptureFramebuffer(const std::string& png, int fb_width,
                                int fb_height) {
  if (fb_width <= 0 || fb_height <= 0) {
    return absl::FailedPreconditionError(
        "the framebuffer is empty (minimised window?)");
  }
  const std::size_t row = static_cast<std::size_t>(fb_width) * 3;
  std::vector<std::uint8_t> pixels(row * fb_height);
  while (glGetError() != GL_NO_ERROR) {
  }  // Only errors of the read below count.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, fb_width, fb_height, GL_RGB, GL_UNSIGNED_BYTE,
               pixels.data());
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    return absl::InternalError(
        absl::StrCat("glReadPixels failed with GL error 0x", absl::Hex(error)));
  }
  // GL rows start at the bottom; images at the top.
  std::vector<std::uint8_t> flipped(pixels.size());
  for (int y = 0; y < fb_height; ++y) {
    std::memcpy(&flipped[y * row], &pixels[(fb_height - 1 - y) * row], row);
  }
  return WritePng(png, flipped, fb_width, fb_height);
}

std::vector<ScreenRect> DrawnImGuiWindows(float fb_scale_x, float fb_scale_y) {
  std::vector<ScreenRect> out;
  const ImGuiContext* context = ImGui::GetCurrentContext();
  if (context == nullptr) return out;
  for (const ImGuiWindow* w : context->Windows) {
    if (!w->Active || w->Hidden ||
        (w->Flags & ImGuiWindowFlags_ChildWindow) != 0)
      continue;
    out.push_back({w->Name, w->Pos.x * fb_scale_x, w->Pos.y * fb_scale_y,
                   w->Size.x * fb_scale_x, w->Size.y * fb_scale_y});
  }
  return out;
}

}  // namespace motiongraph::client
