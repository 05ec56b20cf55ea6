// GLSL programs loaded from the shaders/ directory at run time, so shaders can
// be edited and reloaded (F5) without rebuilding. Compile and link failures
// come back as statuses carrying the driver's info log, which the UI shows.
#ifndef MOTIONGRAPH_CLIENT_SHADER_PROGRAM_H_
#define MOTIONGRAPH_CLIENT_SHADER_PROGRAM_H_

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "client/gl_objects.h"

namespace motiongraph::client {

class ShaderProgram {
 public:
  // Compiles `dir`/`name`.vert and `dir`/`name`.frag and links them. NotFound
  // when a file is missing; InvalidArgument "name.frag: compile failed:\n<info
  // log>" or "name: link failed:\n<info log>". Requires a current GL context.
  static absl::StatusOr<ShaderProgram> Load(const std::string& dir,
                                            const std::string& name);
  static absl::StatusOr<ShaderProgram> FromSource(
      const std::string& name, const std::string& vertex_source,
      const std::string& fragment_source);

  void Use() const { glUseProgram(program_.id()); }
  GLuint id() const { return program_.id(); }
  // Location of a uniform (cached; -1 when the linker dropped it, which GL then
  // ignores).
  GLint Uniform(const char* name) const;

 private:
  GlProgram program_;
  mutable std::map<std::string, GLint, std::less<>> uniforms_;
};

// The shader directory: `flag` if set, else the first of <exe dir>/shaders,
// <exe dir>/../shaders, <exe dir>/../share/motiongraph/shaders and the source
// tree's shaders/ that holds floor.frag. NotFound listing the places tried.
absl::StatusOr<std::string> FindShaderDir(const std::string& flag);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_SHADER_PROGRAM_H_
