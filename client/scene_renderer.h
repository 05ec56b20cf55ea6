// Draws a SceneFrame with OpenGL 3.3 core: sky gradient, checkerboard floor
// with analytic soft capsule shadows, floor ribbons (path, trail), and the
// character as instanced lit capsules. The scene goes into a multisampled
// framebuffer the size of the viewport and is resolved into the window's
// framebuffer there, so ImGui draws on top without multisampling cost.
//
// Shaders come from a directory (see FindShaderDir); a program that fails to
// compile is left out and its log kept in shader_error(), so the UI can show it
// and F5 can retry.
#ifndef MOTIONGRAPH_CLIENT_SCENE_RENDERER_H_
#define MOTIONGRAPH_CLIENT_SCENE_RENDERER_H_

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "client/gl_objects.h"
#include "client/scene.h"
#include "client/shader_program.h"

namespace motiongraph::client {

class SceneRenderer {
 public:
  // Most capsules that cast shadows (the floor shader's uniform arrays hold
  // this many).
  static constexpr int kMaxShadowCasters = 64;

  // Creates meshes and loads the shaders from `shader_dir`. `msaa_samples` 0
  // draws straight into the window; negative picks 4, or 0 on a software
  // rasteriser (llvmpipe, softpipe). Returns the shader errors
  // (InvalidArgument/NotFound with the logs); the renderer is usable either
  // way. Requires a current GL 3.3 context.
  absl::Status Init(const std::string& shader_dir, int msaa_samples);
  absl::Status ReloadShaders();
  const std::string& shader_error() const { return shader_error_; }
  int samples() const { return samples_; }

  // Draws into the default framebuffer of size (fb_width, fb_height) inside
  // frame.viewport.
  void Render(const SceneFrame& frame, int fb_width, int fb_height);

 private:
  void EnsureTarget(int width, int height);
  void DrawSky(const SceneFrame& frame);
  void DrawFloor(const SceneFrame& frame);
  void DrawRibbons(const SceneFrame& frame);
  void DrawCapsules(const SceneFrame& frame);

  std::string shader_dir_;
  std::string shader_error_;
  int samples_ = 4;
  std::optional<ShaderProgram> sky_, floor_, limb_, ribbon_;

  GlFramebuffer target_;
  GlRenderbuffer target_color_, target_depth_;
  int target_width_ = 0, target_height_ = 0;

  GlVertexArray
      empty_vao_;  // The sky's full-screen triangle needs no attributes.
  GlVertexArray floor_vao_;
  GlBuffer floor_vbo_;
  GlVertexArray capsule_vao_;
  GlBuffer capsule_vbo_, capsule_ibo_, capsule_instances_;
  GLsizei capsule_indices_ = 0;
  GlVertexArray ribbon_vao_;
  GlBuffer ribbon_vbo_;
};

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_SCENE_RENDERER_H_
