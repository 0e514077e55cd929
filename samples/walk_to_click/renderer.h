// OpenGL 3.3 core drawing for the walk_to_click sample: a ground grid, a
// GPU-skinned character mesh, primitive shapes for the generated body and
// the overlays, and planar shadows. Needs a current context (epoxy loads
// the entry points).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/offline/character.h"

namespace gait::sample {

// A mesh on the GPU: interleaved position, normal, uv, joints, weights.
struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  void destroy();
};

class Renderer {
 public:
  ~Renderer();
  // Compiles the shaders and builds the primitive shapes. Errors carry the
  // GLSL log.
  Status init();

  // The character's skinned mesh (nullptr = none; then draw_body_capsule).
  // `joint_count` is the skeleton's; the mesh's joint indices must be below it.
  Status set_character_mesh(const SkinnedMesh* mesh, int joint_count);
  bool has_character_mesh() const { return character_.index_count > 0; }

  // Per frame: viewport and camera.
  void begin_frame(int fb_width, int fb_height, const Mat4& view_projection, const Vec3& eye);

  void draw_ground();
  // Skin matrices (joint world * inverse bind), one per joint.
  void draw_character(std::span<const Mat4> skin);
  void draw_sphere(const Vec3& center, float radius, const Vec4& color);
  void draw_capsule(const Vec3& a, const Vec3& b, float radius, const Vec4& color);
  // A flat ring on the ground (y = lift), radii in metres; inner 0 = disc.
  void draw_ring(const Vec3& center, float inner, float outer, const Vec4& color);
  // A flat band along a ground polyline (points' y is the height).
  void draw_ribbon(std::span<const Vec3> points, float width, const Vec4& color);

  // Between begin_shadows() and end_shadows(), draw_character / draw_capsule
  // / draw_sphere draw their planar shadow on the ground instead (each
  // pixel darkened once, through the stencil).
  void begin_shadows();
  void end_shadows();
  // Translucent shapes: blending on, depth writes off.
  void begin_translucent();
  void end_translucent();
  // Overlays that should show through the body (depth test off).
  void set_xray(bool on);
  // For overlay layers: forget the scene's depth; colour writes on or off.
  void clear_depth();
  void set_color_write(bool on);

  // The last error the GL reported (GL_NO_ERROR = none), for the log.
  static GLenum check_error();

 private:
  void draw_mesh(const GpuMesh& m, const Mat4& model, const Vec4& color, bool skinned);
  GLuint lit_ = 0, ground_ = 0;
  GpuMesh sphere_, cylinder_, ground_quad_, character_, ribbon_;
  GLuint bone_buffer_ = 0, bone_texture_ = 0;
  GLuint base_texture_ = 0;
  bool character_textured_ = false;
  Vec4 character_color_{0.8f};
  int joint_count_ = 0;
  bool shadow_pass_ = false;
  Mat4 view_projection_{1.0f};
  Vec3 eye_{0.0f};
  Vec3 light_dir_ = glm::normalize(Vec3(0.45f, 1.0f, 0.35f));  // toward the light
};

}  // namespace gait::sample
