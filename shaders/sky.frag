// Sky: a soft gradient from the horizon colour (shared with the floor's fog) to the zenith.
#version 330 core
in vec2 v_ndc;
uniform mat4 u_inverse_view_projection;
uniform vec3 u_horizon;
uniform vec3 u_zenith;
out vec4 frag_color;
void main() {
  vec4 near_point = u_inverse_view_projection * vec4(v_ndc, -1.0, 1.0);
  vec4 far_point = u_inverse_view_projection * vec4(v_ndc, 1.0, 1.0);
  vec3 dir = normalize(far_point.xyz / far_point.w - near_point.xyz / near_point.w);
  float t = clamp(dir.y, 0.0, 1.0);
  frag_color = vec4(mix(u_horizon, u_zenith, pow(t, 0.55)), 1.0);
}
