// OpenGL drawing of the scene: buffers, render target, draw calls.
#include "client/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <vector>

#include "absl/strings/str_cat.h"

namespace motiongraph::client {
namespace {

constexpr float kFloorHalfSize =
    300.0f;                         // Metres; fog hides the edge long before.
constexpr int kCapsuleSlices = 20;  // Around the axis.
constexpr int kCapsuleRings = 6;    // Per hemisphere.

struct CapsuleVertex {
  glm::vec3 normal;  // Unit direction in the capsule frame (axis = +Y).
  float end;         // 0: sphere around a, 1: sphere around b.
};

struct CapsuleInstance {
  glm::vec4 a_radius;
  glm::vec4 b;
  glm::vec4 color;
};

// A unit sphere split at the equator: the lower half is placed around a, the
// upper around b, and the band between the two equator rings becomes the
// cylinder. Triangles are counter-clockwise seen from outside.
void BuildCapsuleMesh(std::vector<CapsuleVertex>& vertices,
                      std::vector<GLushort>& indices) {
  const int rows = 2 * kCapsuleRings + 2;
  for (int r = 0; r < rows; ++r) {
    const bool top = r > kCapsuleRings;
    const int k = top ? r - (kCapsuleRings + 1) : r;
    const float phi =
        (top ? 0.0f : -1.5707963f) + k * 1.5707963f / kCapsuleRings;
    for (int i = 0; i <= kCapsuleSlices; ++i) {
      const float theta = 6.2831853f * i / kCapsuleSlices;
      vertices.push_back(
          {glm::vec3(std::cos(phi) * std::cos(theta), std::sin(phi),
                     std::cos(phi) * std::sin(theta)),
           top ? 1.0f : 0.0f});
    }
  }
  const int stride = kCapsuleSlices + 1;
  for (int r = 0; r + 1 < rows; ++r) {
    for (int i = 0; i < kCapsuleSlices; ++i) {
      const auto v = [&](int row, int col) {
        return static_cast<GLushort>(row * stride + col);
      };
      indices.insert(indices.end(), {v(r, i), v(r + 1, i), v(r, i + 1)});
      indices.insert(indices.end(),
                     {v(r, i + 1), v(r + 1, i), v(r + 1, i + 1)});
    }
  }
}

void SetVec3(const ShaderProgram& p, const char* name, const glm::vec3& v) {
  glUniform3fv(p.Uniform(name), 1, glm::value_ptr(v));
}
void SetMat4(const ShaderProgram& p, const char* name, const glm::mat4& m) {
  glUniformMatrix4fv(p.Uniform(name), 1, GL_FALSE, glm::value_ptr(m));
}

// Sky and floor share these so the horizon blends into the fog.
const glm::vec3 kHorizon(0.80f, 0.83f, 0.87f);
const glm::vec3 kZenith(0.42f, 0.53f, 0.67f);

}  // namespace

absl::Status SceneRenderer::Init(const std::string& shader_dir,
                                 int msaa_samples) {
  shader_dir_ = shader_dir;
  if (msaa_samples < 0) {
    const char* renderer =
        reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string name = renderer != nullptr ? renderer : "";
    const bool software = name.find("llvmpipe") != std::string::npos ||
                          name.find("softpipe") != std::string::npos ||
                          name.find("swrast") != std::string::npos;
    msaa_samples = software ? 0 : 4;
  }
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(msaa_samples, 0, std::min(8, max_samples));
  empty_vao_ = GlVertexArray::Create();

  // Floor: a unit quad scaled and centred in the vertex shader.
  const float quad[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  floor_vao_ = GlVertexArray::Create();
  floor_vbo_ = GlBuffer::Create();
  glBindVertexArray(floor_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, floor_vbo_.id());
  glBufferData(GL_ARRAY_BUFFER, sizeof(quad), quad, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);

  // Capsules: shared mesh plus per-instance end points, radius and colour.
  std::vector<CapsuleVertex> vertices;
  std::vector<GLushort> indices;
  BuildCapsuleMesh(vertices, indices);
  capsule_indices_ = static_cast<GLsizei>(indices.size());
  capsule_vao_ = GlVertexArray::Create();
  capsule_vbo_ = GlBuffer::Create();
  capsule_ibo_ = GlBuffer::Create();
  capsule_instances_ = GlBuffer::Create();
  glBindVertexArray(capsule_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, capsule_vbo_.id());
  glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(CapsuleVertex),
               vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(CapsuleVertex),
                        nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(CapsuleVertex),
                        reinterpret_cast<void*>(offsetof(CapsuleVertex, end)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, capsule_ibo_.id());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(GLushort),
               indices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, capsule_instances_.id());
  for (int i = 0; i < 3; ++i) {
    glEnableVertexAttribArray(2 + i);
    glVertexAttribPointer(2 + i, 4, GL_FLOAT, GL_FALSE, sizeof(CapsuleInstance),
                          reinterpret_cast<void*>(i * sizeof(glm::vec4)));
    glVertexAttribDivisor(2 + i, 1);
  }

  // Ribbons: position + colour, refilled every frame.
  ribbon_vao_ = GlVertexArray::Create();
  ribbon_vbo_ = GlBuffer::Create();
  glBindVertexArray(ribbon_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_vbo_.id());
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(RibbonVertex),
                        nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(RibbonVertex),
                        reinterpret_cast<void*>(offsetof(RibbonVertex, color)));
  glBindVertexArray(0);
  return ReloadShaders();
}

absl::Status SceneRenderer::ReloadShaders() {
  std::string errors;
  const auto load = [&](const char* name, std::optional<ShaderProgram>& slot) {
    auto program = ShaderProgram::Load(shader_dir_, name);
    if (program.ok()) {
      slot = *std::move(program);
    } else {
      slot.reset();
      absl::StrAppend(&errors, errors.empty() ? "" : "\n",
                      program.status().message());
    }
  };
  load("sky", sky_);
  load("floor", floor_);
  load("limb", limb_);
  load("ribbon", ribbon_);
  shader_error_ = errors;
  if (errors.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("shaders in ", shader_dir_, ":\n", errors));
}

void SceneRenderer::EnsureTarget(int width, int height) {
  if (samples_ == 0 ||
      (target_ && width == target_width_ && height == target_height_))
    return;
  target_ = GlFramebuffer::Create();
  target_color_ = GlRenderbuffer::Create();
  target_depth_ = GlRenderbuffer::Create();
  glBindRenderbuffer(GL_RENDERBUFFER, target_color_.id());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width,
                                   height);
  glBindRenderbuffer(GL_RENDERBUFFER, target_depth_.id());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_,
                                   GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, target_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0,
                            GL_RENDERBUFFER, target_color_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                            GL_RENDERBUFFER, target_depth_.id());
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    samples_ = 0;  // No multisampling here: draw straight into the window.
    target_.reset();
    target_color_.reset();
    target_depth_.reset();
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  target_width_ = width;
  target_height_ = height;
}

void SceneRenderer::Render(const SceneFrame& frame, int fb_width,
                           int fb_height) {
  const Viewport& vp = frame.viewport;
  const int w = std::max(1, static_cast<int>(vp.width));
  const int h = std::max(1, static_cast<int>(vp.height));
  // GL counts rows from the bottom.
  const int gl_x = static_cast<int>(vp.x);
  const int gl_y = fb_height - static_cast<int>(vp.y) - h;
  EnsureTarget(w, h);
  if (target_) {
    glBindFramebuffer(GL_FRAMEBUFFER, target_.id());
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(gl_x, gl_y, w, h);
    glScissor(gl_x, gl_y, w, h);
    glEnable(GL_SCISSOR_TEST);
  }
  glClearColor(kHorizon.r, kHorizon.g, kHorizon.b, 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  DrawSky(frame);
  DrawFloor(frame);
  DrawRibbons(frame);
  DrawCapsules(frame);

  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_SCISSOR_TEST);
  if (target_) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, w, h, gl_x, gl_y, gl_x + w, gl_y + h,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_width, fb_height);
}

void SceneRenderer::DrawSky(const SceneFrame& frame) {
  if (!sky_) return;
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  sky_->Use();
  SetMat4(*sky_, "u_inverse_view_projection",
          glm::inverse(frame.view_projection));
  SetVec3(*sky_, "u_horizon", kHorizon);
  SetVec3(*sky_, "u_zenith", kZenith);
  glBindVertexArray(empty_vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

void SceneRenderer::DrawFloor(const SceneFrame& frame) {
  if (!floor_) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  floor_->Use();
  SetMat4(*floor_, "u_view_projection", frame.view_projection);
  glUniform3f(floor_->Uniform("u_centre_half"), std::round(frame.eye.x),
              std::round(frame.eye.z), kFloorHalfSize);
  SetVec3(*floor_, "u_eye", frame.eye);
  SetVec3(*floor_, "u_horizon", kHorizon);
  // Shadow casters, projected on the floor along the light: (x, z, height,
  // radius) per end.
  std::vector<glm::vec4> a, b;
  if (frame.show_shadows) {
    for (const Capsule& c : frame.capsules) {
      if (static_cast<int>(a.size()) == kMaxShadowCasters) break;
      const auto floor_of = [&](const glm::vec3& p) {
        return glm::vec2(p.x - p.y * frame.light_dir.x / frame.light_dir.y,
                         p.z - p.y * frame.light_dir.z / frame.light_dir.y);
      };
      const glm::vec2 fa = floor_of(c.a), fb = floor_of(c.b);
      a.emplace_back(fa.x, fa.y, std::max(c.a.y, 0.0f), c.radius);
      b.emplace_back(fb.x, fb.y, std::max(c.b.y, 0.0f), 0.0f);
    }
  }
  glUniform1i(floor_->Uniform("u_num_casters"), static_cast<GLint>(a.size()));
  if (!a.empty()) {
    glUniform4fv(floor_->Uniform("u_caster_a"), static_cast<GLsizei>(a.size()),
                 glm::value_ptr(a[0]));
    glUniform4fv(floor_->Uniform("u_caster_b"), static_cast<GLsizei>(b.size()),
                 glm::value_ptr(b[0]));
  }
  glUniform3f(floor_->Uniform("u_shadow_bounds"), frame.shadow_centre.x,
              frame.shadow_centre.y,
              frame.show_shadows ? frame.shadow_radius : 0.0f);
  glBindVertexArray(floor_vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, 6);
}

void SceneRenderer::DrawRibbons(const SceneFrame& frame) {
  if (!ribbon_ || frame.ribbons.empty()) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);  // Decals: later ones paint over earlier ones.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1.0f, -4.0f);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  ribbon_->Use();
  SetMat4(*ribbon_, "u_view_projection", frame.view_projection);
  glBindVertexArray(ribbon_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_vbo_.id());
  glBufferData(GL_ARRAY_BUFFER, frame.ribbons.size() * sizeof(RibbonVertex),
               frame.ribbons.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(frame.ribbons.size()));
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

void SceneRenderer::DrawCapsules(const SceneFrame& frame) {
  if (!limb_ || frame.capsules.empty()) return;
  std::vector<CapsuleInstance> instances;
  instances.reserve(frame.capsules.size());
  for (const Capsule& c : frame.capsules) {
    instances.push_back({glm::vec4(c.a, c.radius), glm::vec4(c.b, 0.0f),
                         glm::vec4(c.color, 1)});
  }
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  limb_->Use();
  SetMat4(*limb_, "u_view_projection", frame.view_projection);
  SetVec3(*limb_, "u_light_dir", frame.light_dir);
  SetVec3(*limb_, "u_eye", frame.eye);
  SetVec3(*limb_, "u_sky", kZenith);
  glBindVertexArray(capsule_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, capsule_instances_.id());
  glBufferData(GL_ARRAY_BUFFER, instances.size() * sizeof(CapsuleInstance),
               instances.data(), GL_STREAM_DRAW);
  glDrawElementsInstanced(GL_TRIANGLES, capsule_indices_, GL_UNSIGNED_SHORT,
                          nullptr, static_cast<GLsizei>(instances.size()));
  glDisable(GL_CULL_FACE);
}

}  // namespace motiongraph::client
