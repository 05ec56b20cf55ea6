// Building the frame's scene: camera, pose, ribbons, shadow parameters, sample
// points.
#include "client/scene.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "client/app_controller.h"
#include "client/drive_ui.h"

namespace motiongraph::client {
namespace {

constexpr int kMaxSamples = 160;  // Per polyline in the sidecar.

glm::vec2 Perp(glm::vec2 d) { return {-d.y, d.x}; }

// Every `step`-th point plus the last, at height y.
void Sample(std::span<const glm::vec2> points, float y,
            std::vector<glm::vec3>& out) {
  if (points.empty()) return;
  const std::size_t step =
      std::max<std::size_t>(1, points.size() / kMaxSamples);
  for (std::size_t i = 0; i < points.size(); i += step) {
    out.push_back({points[i].x, y, points[i].y});
  }
  if ((points.size() - 1) % step != 0)
    out.push_back({points.back().x, y, points.back().y});
}

}  // namespace

void AppendRibbon(std::span<const glm::vec2> points, float y, float width,
                  const glm::vec4& color, std::vector<RibbonVertex>& out) {
  // Drop repeated points: they have no direction.
  std::vector<glm::vec2> p;
  p.reserve(points.size());
  for (const glm::vec2& q : points) {
    if (p.empty() || glm::distance(p.back(), q) > 1e-5f) p.push_back(q);
  }
  if (p.size() < 2) return;
  const float half = 0.5f * width;
  std::vector<glm::vec2> left(p.size()), right(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const glm::vec2 d_out =
        glm::normalize(i + 1 < p.size() ? p[i + 1] - p[i] : p[i] - p[i - 1]);
    const glm::vec2 d_in = i > 0 ? glm::normalize(p[i] - p[i - 1]) : d_out;
    glm::vec2 n = Perp(d_in) + Perp(d_out);
    const float len = glm::length(n);
    n = len > 1e-4f ? n / len : Perp(d_out);
    // Miter: scale so the ribbon keeps its width across the corner, capped at
    // 2x.
    const float scale = 1.0f / std::max(glm::dot(n, Perp(d_out)), 0.5f);
    left[i] = p[i] + n * (half * scale);
    right[i] = p[i] - n * (half * scale);
  }
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const glm::vec3 a(left[i].x, y, left[i].y), b(right[i].x, y, right[i].y);
    const glm::vec3 c(left[i + 1].x, y, left[i + 1].y),
        d(right[i + 1].x, y, right[i + 1].y);
    out.insert(out.end(), {{a, color},
                           {b, color},
                           {c, color},
                           {c, color},
                           {b, color},
                           {d, color}});
  }
}

void AppendDisc(glm::vec2 centre, float y, float inner_radius,
                float outer_radius, const glm::vec4& color,
                std::vector<RibbonVertex>& out) {
  constexpr int kSegments = 32;
  for (int i = 0; i < kSegments; ++i) {
    const float a0 = 6.2831853f * i / kSegments,
                a1 = 6.2831853f * (i + 1) / kSegments;
    const glm::vec2 u0(std::cos(a0), std::sin(a0)),
        u1(std::cos(a1), std::sin(a1));
    const glm::vec3 o0(centre.x + outer_radius * u0.x, y,
                       centre.y + outer_radius * u0.y);
    const glm::vec3 o1(centre.x + outer_radius * u1.x, y,
                       centre.y + outer_radius * u1.y);
    const glm::vec3 i0(centre.x + inner_radius * u0.x, y,
                       centre.y + inner_radius * u0.y);
    const glm::vec3 i1(centre.x + inner_radius * u1.x, y,
                       centre.y + inner_radius * u1.y);
    out.insert(out.end(), {{i0, color}, {o0, color}, {o1, color}});
    if (inner_radius > 0.0f)
      out.insert(out.end(), {{i0, color}, {o1, color}, {i1, color}});
  }
}

// A ring on the floor under every planted contact joint at the clock's frame
// (the nearer of the two frames it blends), ankles larger than toes.
void AppendContactDiscs(const StreamAssembler& stream, const FrameBlend& blend,
                        std::span<const glm::vec3> positions,
                        SceneFrame& frame) {
  const std::uint32_t mask = ContactMaskAt(stream, blend);
  const auto& joints = stream.header().contact_joints();
  for (int i = 0; i < joints.size(); ++i) {
    if (((mask >> i) & 1u) == 0) continue;
    const glm::vec3 p = positions[joints[i]];
    // Per leg the ankle comes first, then its toe (proto StreamHeader); a toe
    // is told by its parent being that ankle (a skeleton with a joint in
    // between gets ankle-sized rings for its toes).
    const bool toe = i > 0 && joints[i] > joints[i - 1] &&
                     stream.skeleton().parents()[joints[i]] == joints[i - 1];
    // A ring, so it shows around the foot standing on it.
    const float outer = toe ? 0.06f : 0.085f;
    AppendDisc(glm::vec2(p.x, p.z), kContactHeight, 0.55f * outer, outer,
               kContactColor, frame.ribbons);
    frame.contact_samples.emplace_back(p.x, kContactHeight, p.z);
  }
}

SceneFrame BuildSceneFrame(const AppState& state) {
  SceneFrame frame;
  const OrbitCamera& camera = state.view.camera;
  frame.viewport = state.view.viewport;
  frame.view = camera.View();
  frame.projection = camera.Projection(frame.viewport.aspect());
  frame.view_projection = frame.projection * frame.view;
  frame.eye = camera.Eye();
  frame.light_dir = glm::normalize(glm::vec3(0.35f, 1.0f, 0.25f));
  frame.show_shadows = state.view.show_shadows;

  // Decal widths: a few pixels at the target's distance, never thinner than 4
  // cm.
  const float px_per_m =
      frame.viewport.height /
      (2.0f * camera.distance * std::tan(0.5f * camera.fov_y));
  const float path_width = std::max(0.04f, 5.0f / std::max(px_per_m, 1e-3f));

  // The path: what is drawn or being drawn, each stretch in the colour of the
  // motion kind it asks for when it asks for several.
  std::vector<glm::vec2> path;
  for (const glm::dvec2& p : state.path.editor.display_points())
    path.emplace_back(p);
  if (state.view.show_path && !path.empty()) {
    // (While a stroke is drawn its kinds are shown as they are.)
    const std::vector<std::string> kinds =
        state.path.editor.stroking()
            ? PathEditor::Resolve(state.path.editor.display_kinds(),
                                  state.synthesis.motion_kind)
            : PathKinds(state);
    std::vector<std::string> seen;
    glm::vec4 end_color = kPathColor;
    std::size_t begin = 0;
    for (std::size_t i = 1; i <= kinds.size(); ++i) {
      if (i < kinds.size() && kinds[i] == kinds[begin]) continue;
      auto it = std::find(seen.begin(), seen.end(), kinds[begin]);
      if (it == seen.end()) it = seen.insert(seen.end(), kinds[begin]);
      const glm::vec4 color =
          kPathKindColors[(it - seen.begin()) % kPathKindColors.size()];
      AppendRibbon(std::span(path).subspan(begin, i - begin + 1), kPathHeight,
                   path_width, color, frame.ribbons);
      end_color = color;
      begin = i;
    }
    if (kinds.empty())
      AppendRibbon(path, kPathHeight, path_width, kPathColor, frame.ribbons);
    AppendDisc(path.front(), kPathHeight, 0.0f, 1.1f * path_width,
               glm::vec4(0.10f, 0.70f, 0.35f, 1.0f), frame.ribbons);
    if (path.size() > 1) {
      AppendDisc(path.back(), kPathHeight, 0.9f * path_width, 1.6f * path_width,
                 end_color, frame.ribbons);
    }
    Sample(path, kPathHeight, frame.path_samples);
  }

  // The trail: root on the floor, played part solid, the rest received so far
  // faint.
  const StreamAssembler& stream = state.synthesis.stream;
  const Clip& motion = stream.motion();
  const FrameBlend blend = state.playback.clock.Blend();
  if (state.view.show_trail && motion.num_frames() > 1) {
    std::vector<glm::vec2> trail;
    trail.reserve(motion.num_frames());
    for (const glm::vec3& r : motion.root_positions)
      trail.emplace_back(r.x, r.z);
    const std::size_t played =
        std::min<std::size_t>(blend.frame0 + 1, trail.size());
    AppendRibbon(std::span(trail).subspan(played - 1), kTrailHeight - 0.002f,
                 0.35f * path_width,
                 glm::vec4(kTrailColor.r, kTrailColor.g, kTrailColor.b, 0.35f),
                 frame.ribbons);
    AppendRibbon(std::span(trail).first(played), kTrailHeight,
                 0.6f * path_width, kTrailColor, frame.ribbons);
    Sample(std::span(trail).first(played), kTrailHeight, frame.trail_samples);
  }

  AppendDriveMarkers(state, frame);

  // The drawing cursor.
  if (state.view.has_cursor_floor && state.view.drawing) {
    AppendDisc(glm::vec2(state.view.cursor_floor), kTrailHeight,
               0.7f * path_width, 1.0f * path_width,
               glm::vec4(1.0f, 1.0f, 1.0f, 0.8f), frame.ribbons);
  }

  // The character at the clock's moment.
  const Skeleton& skeleton = stream.skeleton();
  if (stream.has_header() && motion.num_frames() > 0 &&
      state.synthesis.body.num_joints() == skeleton.num_joints()) {
    const int n = skeleton.num_joints();
    std::vector<glm::quat> local(n), rotations(n);
    std::vector<glm::vec3> positions(n);
    PoseAt(skeleton, motion, blend, local, positions, rotations);
    state.synthesis.body.Capsules(positions, frame.capsules);
    if (state.view.show_contacts)
      AppendContactDiscs(stream, blend, positions, frame);
    glm::vec2 lo(positions[0].x, positions[0].z), hi = lo;
    for (const Capsule& c : frame.capsules) {
      frame.skeleton_samples.push_back(0.5f * (c.a + c.b));
      for (const glm::vec3& e : {c.a, c.b}) {
        // Where the end's shadow falls on the floor along the light.
        const glm::vec2 f(e.x - e.y * frame.light_dir.x / frame.light_dir.y,
                          e.z - e.y * frame.light_dir.z / frame.light_dir.y);
        lo = glm::min(lo, f);
        hi = glm::max(hi, f);
      }
    }
    frame.shadow_centre = 0.5f * (lo + hi);
    frame.shadow_radius = 0.5f * glm::length(hi - lo) + 0.5f;
  }
  return frame;
}

}  // namespace motiongraph::client
