// Floor: an anti-aliased 1 m checkerboard with distance fog, and soft shadows of the character's
// capsules computed analytically: each capsule's segment is projected on the floor along the
// light (on the CPU); a floor point is shadowed by how deep it lies inside the projected capsule,
// with a penumbra that widens with the caster's height.
#version 330 core
in vec3 v_world;
uniform vec3 u_eye;
uniform vec3 u_horizon;
uniform int u_num_casters;
uniform vec4 u_caster_a[64];  // floor x, floor z, height, radius
uniform vec4 u_caster_b[64];  // floor x, floor z, height, unused
uniform vec3 u_shadow_bounds; // centre x, centre z, radius (0: no shadows)
out vec4 frag_color;

// Box-filtered checker (integral of the square wave over the pixel footprint): no moire.
float Checker(vec2 p) {
  vec2 w = max(fwidth(p), vec2(1e-4));
  vec2 i = 2.0 * (abs(fract((p - 0.5 * w) * 0.5) - 0.5) - abs(fract((p + 0.5 * w) * 0.5) - 0.5)) / w;
  return 0.5 - 0.5 * i.x * i.y;
}

float Shadow(vec2 p) {
  if (u_shadow_bounds.z <= 0.0 || distance(p, u_shadow_bounds.xy) > u_shadow_bounds.z) return 0.0;
  float occlusion = 0.0;
  for (int i = 0; i < u_num_casters; ++i) {
    vec2 a = u_caster_a[i].xy;
    vec2 ab = u_caster_b[i].xy - a;
    float t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-8), 0.0, 1.0);
    float d = distance(p, a + t * ab);
    float height = mix(u_caster_a[i].z, u_caster_b[i].z, t);
    float radius = u_caster_a[i].w;
    float penumbra = 0.025 + 0.12 * height;
    float s = 1.0 - smoothstep(radius - 0.5 * penumbra, radius + penumbra, d);
    // Higher limbs cast lighter shadows (more light wraps around them).
    s *= mix(0.55, 0.28, clamp(height / 1.7, 0.0, 1.0));
    occlusion = max(occlusion, s);
  }
  return occlusion;
}

void main() {
  vec2 p = v_world.xz;
  float c = Checker(p);
  vec3 light_tile = vec3(0.80, 0.81, 0.82);
  vec3 dark_tile = vec3(0.66, 0.675, 0.69);
  vec3 color = mix(light_tile, dark_tile, c);
  color *= 1.0 - Shadow(p);
  float dist = distance(v_world, u_eye);
  float fog = 1.0 - exp(-pow(dist / 70.0, 2.0));
  frag_color = vec4(mix(color, u_horizon, fog), 1.0);
}
