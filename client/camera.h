// The orbit camera of the 3D view and the maths between screen pixels and the
// floor. GL-free.
//
// The camera looks at `target` from `distance` metres away; the eye sits at
// `yaw` radians about +Y (yaw 0 puts the eye on the +Z side) and `pitch`
// radians above the floor. Screen positions are framebuffer pixels with the
// origin at the top-left of the window (as images and the mouse count them); a
// Viewport is the rectangle of the framebuffer the scene is drawn into.
#ifndef MOTIONGRAPH_CLIENT_CAMERA_H_
#define MOTIONGRAPH_CLIENT_CAMERA_H_

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>

namespace motiongraph::client {

struct Viewport {
  float
      x = 0,
      y = 0;  // Top-left corner, framebuffer pixels from the window's top-left.
  float width = 1, height = 1;
  float aspect() const { return height > 0 ? width / height : 1.0f; }
  bool Contains(glm::vec2 p) const {
    return p.x >= x && p.y >= y && p.x < x + width && p.y < y + height;
  }
};

struct OrbitCamera {
  static constexpr float kMinDistance = 0.5f;
  static constexpr float kMaxDistance = 200.0f;
  static constexpr float kMinPitch = 0.03f;  // Just above the floor.
  static constexpr float kMaxPitch = 1.55f;  // Just short of straight down.

  glm::vec3 target{0.0f, 0.8f, 0.0f};
  float yaw = 0.75f;
  float pitch = 0.62f;
  float distance = 7.0f;
  float fov_y = 0.7854f;  // 45 degrees.
  float near_m = 0.05f;
  float far_m = 600.0f;
  // Off-axis shift of the image in normalised device coordinates (2 = the
  // viewport's width): negative moves the target left of the viewport's centre,
  // e.g. into the part an overlay leaves free.
  float lens_shift_x = 0.0f;

  glm::vec3 Eye() const;
  glm::mat4 View() const;
  glm::mat4 Projection(float aspect) const;

  // Mouse gestures, in framebuffer pixels of motion.
  void Orbit(glm::vec2 delta_px);
  // Moves the target in the camera's plane so the floor point under the cursor
  // follows it.
  void Pan(glm::vec2 delta_px, const Viewport& viewport);
  // Positive steps zoom in; each step is 12%.
  void Zoom(float steps);
  // Looks at the box [lo, hi] on the floor (x, z in metres) so that all of it,
  // with a person's height above it, is in view in an unshifted viewport of
  // `aspect`.
  void Frame(glm::vec2 lo, glm::vec2 hi, float aspect);
};

// Ray from the eye through a screen position: origin and unit direction, world
// frame.
struct Ray {
  glm::vec3 origin;
  glm::vec3 direction;
};
Ray ScreenRay(const OrbitCamera& camera, const Viewport& viewport,
              glm::vec2 screen_px);

// The floor point (x, z) under a screen position, if the ray hits y = 0 in
// front of the eye within `max_distance_m` (looking at the horizon must not
// give points kilometres away).
std::optional<glm::dvec2> FloorUnderCursor(const OrbitCamera& camera,
                                           const Viewport& viewport,
                                           glm::vec2 screen_px,
                                           float max_distance_m = 150.0f);

// Screen position of a world point, or nothing when it is behind the eye.
std::optional<glm::vec2> ProjectToScreen(const glm::mat4& view_projection,
                                         const Viewport& viewport,
                                         const glm::vec3& world);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_CAMERA_H_
