// What the 3D view shows this frame, as plain data: camera matrices, the
// character's capsules, floor ribbons for the path (blue) and trail (red),
// shadow parameters, and the world points the headless sidecar reports. Built
// from the AppState without GL, so it is unit-tested; the SceneRenderer only
// uploads and draws it.
#ifndef MOTIONGRAPH_CLIENT_SCENE_H_
#define MOTIONGRAPH_CLIENT_SCENE_H_

#include <array>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "client/app_state.h"
#include "client/body_model.h"
#include "client/camera.h"

namespace motiongraph::client {

// Colours of the seed's figures: the drawn path blue, the character's root
// trail red.
inline constexpr glm::vec4 kPathColor{0.13f, 0.38f, 0.98f, 1.0f};
// A path asking for several motion kinds: the first kind it asks for in
// kPathColor, the next in orange, then purple and teal.
inline constexpr std::array<glm::vec4, 4> kPathKindColors{
    kPathColor, glm::vec4{0.98f, 0.55f, 0.13f, 1.0f},
    glm::vec4{0.62f, 0.30f, 0.90f, 1.0f}, glm::vec4{0.10f, 0.70f, 0.70f, 1.0f}};
inline constexpr glm::vec4 kTrailColor{0.92f, 0.11f, 0.09f, 1.0f};
// Heights of the floor decals (metres), so they layer without fighting the
// floor's depth.
inline constexpr float kPathHeight = 0.004f;
inline constexpr float kTrailHeight = 0.008f;
// Foot-contact discs: above the trail, amber so they read against the red
// trail and the grey floor.
inline constexpr float kContactHeight = 0.011f;
inline constexpr glm::vec4 kContactColor{1.0f, 0.72f, 0.1f, 0.95f};

struct RibbonVertex {
  glm::vec3 position;
  glm::vec4 color;
};

struct SceneFrame {
  Viewport viewport;
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::mat4 view_projection{1.0f};
  glm::vec3 eye{0.0f};
  glm::vec3 light_dir{0.0f, 1.0f, 0.0f};  // Unit, towards the light.
  std::vector<Capsule> capsules;          // The character.
  std::vector<RibbonVertex> ribbons;  // Triangles on the floor, drawn in order.
  bool show_shadows = true;
  glm::vec2 shadow_centre{0.0f};  // Floor point around which shadows fall.
  float shadow_radius = 0.0f;     // 0: nothing casts a shadow.
  // World points the headless sidecar projects (samples of each, not every
  // vertex).
  std::vector<glm::vec3> path_samples;
  std::vector<glm::vec3> trail_samples;     // Played part only.
  std::vector<glm::vec3> skeleton_samples;  // Capsule mid points.
  std::vector<glm::vec3> contact_samples;   // Planted joints' floor discs.
};

// Triangles of a flat ribbon along `points` (x, z) at height `y`, `width`
// metres wide, mitred at corners (miter length capped so spikes stay short).
// Appends to `out`; fewer than 2 points add nothing.
void AppendRibbon(std::span<const glm::vec2> points, float y, float width,
                  const glm::vec4& color, std::vector<RibbonVertex>& out);
// A flat ring (inner radius > 0) or disc (inner radius 0) at (centre, y).
void AppendDisc(glm::vec2 centre, float y, float inner_radius,
                float outer_radius, const glm::vec4& color,
                std::vector<RibbonVertex>& out);

// Everything for this frame. Poses the character at the playback clock's
// moment.
SceneFrame BuildSceneFrame(const AppState& state);

// The foot contacts the scene shows at `blend` (bit i: the header's
// contact_joints[i] is planted): those of the nearer of the two frames it
// blends, none when that frame has no contacts received.
inline std::uint32_t ContactMaskAt(const StreamAssembler& stream,
                                   const FrameBlend& blend) {
  const int f = blend.alpha < 0.5f ? blend.frame0 : blend.frame1;
  if (f < 0 || static_cast<std::size_t>(f) >= stream.contacts().size()) {
    return 0;
  }
  return stream.contacts()[f];
}

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_SCENE_H_
