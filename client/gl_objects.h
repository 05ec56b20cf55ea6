// Move-only RAII owners of OpenGL object names (house style §5): a GlObject
// deletes its name when it dies, can be moved but not copied, and is empty (id
// 0) after a move. Requires a current GL context for creation and destruction,
// so owners must die before the context does.
#ifndef MOTIONGRAPH_CLIENT_GL_OBJECTS_H_
#define MOTIONGRAPH_CLIENT_GL_OBJECTS_H_

#include <epoxy/gl.h>

#include <utility>

namespace motiongraph::client {

template <typename Traits>
class GlObject {
 public:
  GlObject() = default;
  explicit GlObject(GLuint id) : id_(id) {}
  ~GlObject() { reset(); }
  GlObject(GlObject&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  GlObject& operator=(GlObject&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;

  // A new name (Traits::Create); not for shaders, which need a type.
  static GlObject Create() { return GlObject(Traits::Create()); }

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_ != 0) Traits::Destroy(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

struct GlBufferTraits {
  static GLuint Create() {
    GLuint id = 0;
    glGenBuffers(1, &id);
    return id;
  }
  static void Destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct GlVertexArrayTraits {
  static GLuint Create() {
    GLuint id = 0;
    glGenVertexArrays(1, &id);
    return id;
  }
  static void Destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct GlFramebufferTraits {
  static GLuint Create() {
    GLuint id = 0;
    glGenFramebuffers(1, &id);
    return id;
  }
  static void Destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};
struct GlRenderbufferTraits {
  static GLuint Create() {
    GLuint id = 0;
    glGenRenderbuffers(1, &id);
    return id;
  }
  static void Destroy(GLuint id) { glDeleteRenderbuffers(1, &id); }
};
struct GlShaderTraits {
  static void Destroy(GLuint id) { glDeleteShader(id); }
};
struct GlProgramTraits {
  static GLuint Create() { return glCreateProgram(); }
  static void Destroy(GLuint id) { glDeleteProgram(id); }
};

using GlBuffer = GlObject<GlBufferTraits>;
using GlVertexArray = GlObject<GlVertexArrayTraits>;
using GlFramebuffer = GlObject<GlFramebufferTraits>;
using GlRenderbuffer = GlObject<GlRenderbufferTraits>;
using GlShader = GlObject<GlShaderTraits>;
using GlProgram = GlObject<GlProgramTraits>;

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_GL_OBJECTS_H_
