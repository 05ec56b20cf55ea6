// Character limbs: one instanced capsule mesh. Each vertex is a unit direction n in a frame whose
// +Y is the limb axis, and an end flag (0: around a, 1: around b); the vertex lands at
// mix(a, b, end) + radius * (frame * n), so the caps stay round whatever the limb's length.
#version 330 core
layout(location = 0) in vec3 a_normal;
layout(location = 1) in float a_end;
layout(location = 2) in vec4 i_a_radius;  // a (metres, world), radius
layout(location = 3) in vec4 i_b;         // b (metres, world)
layout(location = 4) in vec4 i_color;
uniform mat4 u_view_projection;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;
void main() {
  vec3 a = i_a_radius.xyz;
  vec3 axis = i_b.xyz - a;
  float len = length(axis);
  vec3 y = len > 1e-5 ? axis / len : vec3(0.0, 1.0, 0.0);
  vec3 helper = abs(y.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 x = normalize(cross(helper, y));
  vec3 z = cross(x, y);
  vec3 n = x * a_normal.x + y * a_normal.y + z * a_normal.z;
  v_world = a + axis * a_end + i_a_radius.w * n;
  v_normal = n;
  v_color = i_color.rgb;
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
