// Floor: a large square on y = 0 centred under the eye (the fog hides its edge).
#version 330 core
layout(location = 0) in vec2 a_corner;  // [-1, 1]^2
uniform mat4 u_view_projection;
uniform vec3 u_centre_half;  // centre x, centre z, half size (metres)
out vec3 v_world;
void main() {
  v_world = vec3(u_centre_half.x + a_corner.x * u_centre_half.z, 0.0,
                 u_centre_half.y + a_corner.y * u_centre_half.z);
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
