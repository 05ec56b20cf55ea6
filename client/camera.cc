// Orbit camera, screen rays and projection.
#include "client/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace motiongraph::client {

glm::vec3 OrbitCamera::Eye() const {
  // Spherical coordinates around the target: yaw about +Y, pitch above the
  // floor.
  const glm::vec3 offset(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                         std::cos(pitch) * std::cos(yaw));
  return target + distance * offset;
}

glm::mat4 OrbitCamera::View() const {
  return glm::lookAt(Eye(), target, glm::vec3(0.0f, 1.0f, 0.0f));
}

glm::mat4 OrbitCamera::Projection(float aspect) const {
  // x_ndc' = x_ndc + shift: add shift * w to clip x.
  glm::mat4 shift(1.0f);
  shift[3][0] = lens_shift_x;
  return shift *
         glm::perspective(fov_y, std::max(aspect, 1e-3f), near_m, far_m);
}

void OrbitCamera::Orbit(glm::vec2 delta_px) {
  constexpr float kRadiansPerPixel = 0.006f;
  yaw -= delta_px.x * kRadiansPerPixel;
  pitch =
      std::clamp(pitch + delta_px.y * kRadiansPerPixel, kMinPitch, kMaxPitch);
  yaw = std::remainder(yaw, 6.2831853f);
}

void OrbitCamera::Pan(glm::vec2 delta_px, const Viewport& viewport) {
  // World metres per pixel at the target's depth.
  const float metres_per_px = 2.0f * distance * std::tan(0.5f * fov_y) /
                              std::max(viewport.height, 1.0f);
  const glm::vec3 forward = glm::normalize(target - Eye());
  const glm::vec3 right =
      glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
  const glm::vec3 up = glm::cross(right, forward);
  target += (-delta_px.x * right + delta_px.y * up) * metres_per_px;
  target.y = std::clamp(target.y, -5.0f, 20.0f);
}

void OrbitCamera::Zoom(float steps) {
  distance =
      std::clamp(distance * std::pow(0.88f, steps), kMinDistance, kMaxDistance);
}

void OrbitCamera::Frame(glm::vec2 lo, glm::vec2 hi, float aspect) {
  // A margin around the box, and a character's height above it.
  lo -= glm::vec2(0.5f);
  hi += glm::vec2(0.5f);
  const glm::vec2 centre = 0.5f * (lo + hi);
  target = glm::vec3(centre.x, 0.5f, centre.y);
  const glm::vec3 corners[] = {{lo.x, 0, lo.y},    {hi.x, 0, lo.y},
                               {lo.x, 0, hi.y},    {hi.x, 0, hi.y},
                               {lo.x, 1.8f, lo.y}, {hi.x, 1.8f, lo.y},
                               {lo.x, 1.8f, hi.y}, {hi.x, 1.8f, hi.y}};
  const auto fits = [&](float d) {
    distance = d;
    const glm::mat4 vp =
        glm::perspective(fov_y, std::max(aspect, 1e-3f), near_m, far_m) *
        View();
    for (const glm::vec3& c : corners) {
      const glm::vec4 clip = vp * glm::vec4(c, 1.0f);
      if (clip.w <= near_m || std::abs(clip.x) > 0.92f * clip.w ||
          std::abs(clip.y) > 0.9f * clip.w) {
        return false;
      }
    }
    return true;
  };
  // The smallest distance at which the whole box is in view (fitting is
  // monotonic in distance).
  float near_d = kMinDistance, far_d = kMaxDistance;
  if (!fits(far_d)) return;
  for (int i = 0; i < 40; ++i) {
    const float mid = 0.5f * (near_d + far_d);
    (fits(mid) ? far_d : near_d) = mid;
  }
  distance = far_d;
}

Ray ScreenRay(const OrbitCamera& camera, const Viewport& viewport,
              glm::vec2 screen_px) {
  // Normalised device coordinates: x right, y up, in [-1, 1] over the viewport.
  const float ndc_x =
      2.0f * (screen_px.x - viewport.x) / std::max(viewport.width, 1.0f) - 1.0f;
  const float ndc_y = 1.0f - 2.0f * (screen_px.y - viewport.y) /
                                 std::max(viewport.height, 1.0f);
  const glm::mat4 inverse =
      glm::inverse(camera.Projection(viewport.aspect()) * camera.View());
  glm::vec4 near_point = inverse * glm::vec4(ndc_x, ndc_y, -1.0f, 1.0f);
  glm::vec4 far_point = inverse * glm::vec4(ndc_x, ndc_y, 1.0f, 1.0f);
  near_point /= near_point.w;
  far_point /= far_point.w;
  return {glm::vec3(near_point),
          glm::normalize(glm::vec3(far_point) - glm::vec3(near_point))};
}

std::optional<glm::dvec2> FloorUnderCursor(const OrbitCamera& camera,
                                           const Viewport& viewport,
                                           glm::vec2 screen_px,
                                           float max_distance_m) {
  const Ray ray = ScreenRay(camera, viewport, screen_px);
  // y(t) = origin.y + t * direction.y = 0.
  if (!(ray.direction.y < -1e-4f)) return std::nullopt;
  const float t = -ray.origin.y / ray.direction.y;
  if (t < 0.0f) return std::nullopt;
  const glm::vec3 hit = ray.origin + t * ray.direction;
  if (glm::length(glm::vec2(hit.x - camera.target.x, hit.z - camera.target.z)) >
      max_distance_m) {
    return std::nullopt;
  }
  return glm::dvec2(hit.x, hit.z);
}

std::optional<glm::vec2> ProjectToScreen(const glm::mat4& view_projection,
                                         const Viewport& viewport,
                                         const glm::vec3& world) {
  const glm::vec4 clip = view_projection * glm::vec4(world, 1.0f);
  if (clip.w <= 1e-6f) return std::nullopt;
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return glm::vec2(viewport.x + (ndc.x + 1.0f) * 0.5f * viewport.width,
                   viewport.y + (1.0f - ndc.y) * 0.5f * viewport.height);
}

}  // namespace motiongraph::client
