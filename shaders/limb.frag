// Character limbs: wrapped diffuse key light, sky/ground hemisphere fill, a soft specular, a rim
// light to separate the figure from the floor, and darkening near the floor (contact occlusion).
#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;
uniform vec3 u_light_dir;  // towards the light
uniform vec3 u_eye;
uniform vec3 u_sky;
out vec4 frag_color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  float diffuse = max(dot(n, u_light_dir) * 0.8 + 0.2, 0.0);
  vec3 hemisphere = mix(vec3(0.34, 0.31, 0.28), u_sky * 0.9 + 0.1, 0.5 + 0.5 * n.y);
  float occlusion = mix(0.6, 1.0, smoothstep(0.0, 0.4, v_world.y));
  vec3 h = normalize(u_light_dir + v);
  float specular = pow(max(dot(n, h), 0.0), 32.0) * 0.22;
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.18;
  vec3 color = v_color * (0.78 * diffuse + 0.45 * hemisphere * occlusion) + specular + rim;
  frag_color = vec4(color, 1.0);
}
