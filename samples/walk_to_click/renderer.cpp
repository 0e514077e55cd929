#include "renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

// stb_image decodes the character's base-colour texture (PNG/JPEG bytes
// embedded in the glTF). Static, so it never clashes with another copy.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb/stb_image.h>

namespace gait::sample {
namespace {

struct Vertex {
  float position[3];
  float normal[3];
  float uv[2];
  uint16_t joints[4];
  float weights[4];
};

constexpr const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in uvec4 a_joints;
layout(location = 4) in vec4 a_weights;
uniform mat4 u_view_projection;
uniform mat4 u_model;
uniform mat4 u_shadow;
uniform int u_skinned;
uniform int u_shadow_pass;
uniform samplerBuffer u_bones;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_world;
mat4 bone(uint j) {
  int b = int(j) * 4;
  return mat4(texelFetch(u_bones, b), texelFetch(u_bones, b + 1),
              texelFetch(u_bones, b + 2), texelFetch(u_bones, b + 3));
}
void main() {
  mat4 m = u_model;
  if (u_skinned != 0) {
    m = a_weights.x * bone(a_joints.x) + a_weights.y * bone(a_joints.y) +
        a_weights.z * bone(a_joints.z) + a_weights.w * bone(a_joints.w);
  }
  vec4 w = m * vec4(a_position, 1.0);
  v_normal = mat3(m) * a_normal;
  if (u_shadow_pass != 0) w = u_shadow * w;
  v_world = w.xyz;
  v_uv = a_uv;
  gl_Position = u_view_projection * w;
}
)";

// Hemispheric ambient (sky above, warm ground bounce below) plus one
// directional light with a soft specular, in linear space.
constexpr const char* kLitFragment = R"(#version 330 core
in vec3 v_normal;
in vec2 v_uv;
in vec3 v_world;
uniform vec4 u_color;
uniform int u_textured;
uniform int u_unlit;
uniform int u_shadow_pass;
uniform sampler2D u_texture;
uniform vec3 u_light_dir;
uniform vec3 u_eye;
out vec4 o_color;
void main() {
  if (u_shadow_pass != 0) { o_color = vec4(0.06, 0.07, 0.09, 0.35); return; }
  vec4 base = u_color;
  if (u_textured != 0) base *= texture(u_texture, v_uv);
  if (u_unlit != 0) { o_color = base; return; }
  vec3 albedo = pow(base.rgb, vec3(2.2));
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 sky = vec3(0.55, 0.65, 0.82);
  vec3 bounce = vec3(0.32, 0.28, 0.24);
  vec3 ambient = mix(bounce, sky, 0.5 + 0.5 * n.y) * 0.6;
  float diffuse = max(dot(n, u_light_dir), 0.0);
  vec3 v = normalize(u_eye - v_world);
  vec3 h = normalize(v + u_light_dir);
  float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.12 * step(0.0, diffuse);
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.12;
  vec3 c = albedo * (ambient + vec3(1.0, 0.95, 0.88) * diffuse * 0.9) + spec + rim * sky;
  o_color = vec4(pow(c, vec3(1.0 / 2.2)), base.a);
}
)";

constexpr const char* kGroundVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view_projection;
out vec3 v_world;
void main() {
  v_world = a_position;
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

// A 1 m grid with 5 m major lines and the x (red) and z (blue) axes,
// antialiased with screen-space derivatives and faded into the fog.
constexpr const char* kGroundFragment = R"(#version 330 core
in vec3 v_world;
uniform vec3 u_eye;
uniform vec3 u_fog;
out vec4 o_color;
float line(vec2 p, float spacing, float width_px) {
  vec2 q = p / spacing;
  vec2 d = fwidth(q);
  vec2 g = abs(fract(q - 0.5) - 0.5) / (d * width_px);
  return 1.0 - min(min(g.x, g.y), 1.0);
}
void main() {
  vec2 p = v_world.xz;
  float dist = length(v_world - u_eye);
  float fade = 1.0 - smoothstep(12.0, 60.0, dist);
  vec3 c = vec3(0.74, 0.75, 0.72);
  c = mix(c, vec3(0.60, 0.61, 0.59), line(p, 1.0, 1.0) * fade);
  c = mix(c, vec3(0.42, 0.43, 0.43), line(p, 5.0, 1.5) * (0.4 + 0.6 * fade));
  vec2 d = fwidth(p) * 1.5;
  c = mix(c, vec3(0.80, 0.25, 0.22), (1.0 - min(abs(p.y) / d.y, 1.0)) * fade);
  c = mix(c, vec3(0.22, 0.38, 0.85), (1.0 - min(abs(p.x) / d.x, 1.0)) * fade);
  c = mix(c, u_fog, smoothstep(25.0, 95.0, dist));
  o_color = vec4(c, 1.0);
}
)";

Result<GLuint> compile(GLenum type, const char* source, const char* name) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    return Status{StatusCode::kInternal, std::string(name) + " shader: " + log};
  }
  return s;
}

Result<GLuint> link(const char* vs, const char* fs, const char* name) {
  Result<GLuint> v = compile(GL_VERTEX_SHADER, vs, name);
  if (!v.ok()) return v.status();
  Result<GLuint> f = compile(GL_FRAGMENT_SHADER, fs, name);
  if (!f.ok()) return f.status();
  GLuint p = glCreateProgram();
  glAttachShader(p, *v);
  glAttachShader(p, *f);
  glLinkProgram(p);
  glDeleteShader(*v);
  glDeleteShader(*f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    return Status{StatusCode::kInternal, std::string(name) + " program: " + log};
  }
  return p;
}

void set_attributes() {
  const GLsizei stride = sizeof(Vertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, uv)));
  glEnableVertexAttribArray(3);
  glVertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, stride,
                         reinterpret_cast<void*>(offsetof(Vertex, joints)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, weights)));
}

GpuMesh upload(const std::vector<Vertex>& v, const std::vector<uint32_t>& idx) {
  GpuMesh m;
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &m.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(uint32_t)),
               idx.data(), GL_STATIC_DRAW);
  set_attributes();
  glBindVertexArray(0);
  m.index_count = static_cast<GLsizei>(idx.size());
  return m;
}

Vertex vertex(Vec3 p, Vec3 n, Vec2 uv = Vec2(0.0f)) {
  Vertex v{};
  v.position[0] = p.x, v.position[1] = p.y, v.position[2] = p.z;
  v.normal[0] = n.x, v.normal[1] = n.y, v.normal[2] = n.z;
  v.uv[0] = uv.x, v.uv[1] = uv.y;
  v.weights[0] = 1.0f;
  return v;
}

GpuMesh make_sphere(int slices, int stacks) {
  std::vector<Vertex> v;
  std::vector<uint32_t> idx;
  for (int i = 0; i <= stacks; ++i) {
    const float phi = kPi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const float th = 2.0f * kPi * j / slices;
      const Vec3 n(std::sin(phi) * std::cos(th), std::cos(phi), std::sin(phi) * std::sin(th));
      v.push_back(vertex(n, n));
    }
  }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = i * (slices + 1) + j, b = a + slices + 1;
      idx.insert(idx.end(), {a, a + 1, b, a + 1, b + 1, b});
    }
  return upload(v, idx);
}

// Unit cylinder along +Y from y = 0 to 1, radius 1, open ends (the capsule
// caps are spheres).
GpuMesh make_cylinder(int slices) {
  std::vector<Vertex> v;
  std::vector<uint32_t> idx;
  for (int j = 0; j <= slices; ++j) {
    const float th = 2.0f * kPi * j / slices;
    const Vec3 n(std::cos(th), 0.0f, std::sin(th));
    v.push_back(vertex(n, n));
    v.push_back(vertex(n + Vec3(0.0f, 1.0f, 0.0f), n));
  }
  for (int j = 0; j < slices; ++j) {
    const uint32_t a = 2 * j;
    idx.insert(idx.end(), {a, a + 1, a + 2, a + 1, a + 3, a + 2});
  }
  return upload(v, idx);
}

GpuMesh make_ground(float half) {
  const Vec3 up(0.0f, 1.0f, 0.0f);
  std::vector<Vertex> v = {vertex({-half, 0, -half}, up), vertex({half, 0, -half}, up),
                           vertex({half, 0, half}, up), vertex({-half, 0, half}, up)};
  return upload(v, {0, 2, 1, 0, 3, 2});
}

void set_mat4(GLuint p, const char* name, const Mat4& m) {
  glUniformMatrix4fv(glGetUniformLocation(p, name), 1, GL_FALSE, glm::value_ptr(m));
}
void set_int(GLuint p, const char* name, int v) { glUniform1i(glGetUniformLocation(p, name), v); }
void set_vec3(GLuint p, const char* name, const Vec3& v) {
  glUniform3f(glGetUniformLocation(p, name), v.x, v.y, v.z);
}
void set_vec4(GLuint p, const char* name, const Vec4& v) {
  glUniform4f(glGetUniformLocation(p, name), v.x, v.y, v.z, v.w);
}

// Rotation taking +Y onto the unit vector d.
Mat4 align_y(const Vec3& d) {
  const Vec3 y(0.0f, 1.0f, 0.0f);
  const float c = glm::dot(y, d);
  if (c > 0.9999f) return Mat4(1.0f);
  if (c < -0.9999f) return glm::rotate(Mat4(1.0f), kPi, Vec3(1.0f, 0.0f, 0.0f));
  const Vec3 axis = glm::normalize(glm::cross(y, d));
  return glm::rotate(Mat4(1.0f), std::acos(c), axis);
}

}  // namespace

void GpuMesh::destroy() {
  if (ebo) glDeleteBuffers(1, &ebo);
  if (vbo) glDeleteBuffers(1, &vbo);
  if (vao) glDeleteVertexArrays(1, &vao);
  *this = {};
}

Renderer::~Renderer() {
  // The context may be gone at exit; the OS reclaims GPU objects with it.
}

Status Renderer::init() {
  Result<GLuint> lit = link(kLitVertex, kLitFragment, "lit");
  if (!lit.ok()) return lit.status();
  lit_ = *lit;
  Result<GLuint> ground = link(kGroundVertex, kGroundFragment, "ground");
  if (!ground.ok()) return ground.status();
  ground_ = *ground;
  sphere_ = make_sphere(24, 16);
  cylinder_ = make_cylinder(24);
  ground_quad_ = make_ground(150.0f);
  // The streaming mesh of rings and ribbons.
  glGenVertexArrays(1, &ribbon_.vao);
  glBindVertexArray(ribbon_.vao);
  glGenBuffers(1, &ribbon_.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_.vbo);
  set_attributes();
  glBindVertexArray(0);
  // Bones: a texture buffer of 4 RGBA32F texels per joint (no uniform
  // array limit on the joint count).
  glGenBuffers(1, &bone_buffer_);
  glBindBuffer(GL_TEXTURE_BUFFER, bone_buffer_);
  glBufferData(GL_TEXTURE_BUFFER, sizeof(Mat4), nullptr, GL_DYNAMIC_DRAW);
  glGenTextures(1, &bone_texture_);
  glBindTexture(GL_TEXTURE_BUFFER, bone_texture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, bone_buffer_);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glUseProgram(lit_);
  set_int(lit_, "u_texture", 0);
  set_int(lit_, "u_bones", 1);
  glUseProgram(0);
  if (GLenum e = check_error(); e != GL_NO_ERROR)
    return {StatusCode::kInternal, "renderer init: GL error " + std::to_string(e)};
  return Status::Ok();
}

Status Renderer::set_character_mesh(const SkinnedMesh* mesh, int joint_count) {
  character_.destroy();
  if (base_texture_) glDeleteTextures(1, &base_texture_);
  base_texture_ = 0;
  character_textured_ = false;
  joint_count_ = joint_count;
  glBindBuffer(GL_TEXTURE_BUFFER, bone_buffer_);
  glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(std::max(1, joint_count) * sizeof(Mat4)),
               nullptr, GL_DYNAMIC_DRAW);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  if (!mesh) return Status::Ok();
  const size_t n = mesh->positions.size();
  if (mesh->normals.size() != n || mesh->joints.size() != n || mesh->weights.size() != n ||
      (!mesh->uvs.empty() && mesh->uvs.size() != n))
    return {StatusCode::kInvalidArgument,
            "mesh: positions, normals, joints, weights (and uvs) must have one entry per vertex"};
  if (static_cast<int>(mesh->inverse_bind.size()) != joint_count)
    return {StatusCode::kInvalidArgument,
            "mesh: " + std::to_string(mesh->inverse_bind.size()) + " inverse bind matrices for " +
                std::to_string(joint_count) + " joints"};
  std::vector<Vertex> v(n);
  for (size_t i = 0; i < n; ++i) {
    v[i] = vertex(mesh->positions[i], mesh->normals[i],
                  mesh->uvs.empty() ? Vec2(0.0f) : mesh->uvs[i]);
    for (int k = 0; k < 4; ++k) {
      if (mesh->joints[i][k] >= joint_count)
        return {StatusCode::kInvalidArgument,
                "mesh: vertex " + std::to_string(i) + " names joint " +
                    std::to_string(mesh->joints[i][k]) + " of " + std::to_string(joint_count)};
      v[i].joints[k] = mesh->joints[i][k];
      v[i].weights[k] = mesh->weights[i][k];
    }
  }
  for (uint32_t i : mesh->indices)
    if (i >= n)
      return {StatusCode::kInvalidArgument, "mesh: index " + std::to_string(i) + " out of range"};
  character_ = upload(v, mesh->indices);
  character_color_ = mesh->base_color;
  if (!mesh->base_color_image.empty() && !mesh->uvs.empty()) {
    int w = 0, h = 0, ch = 0;
    stbi_uc* px = stbi_load_from_memory(mesh->base_color_image.data(),
                                        static_cast<int>(mesh->base_color_image.size()), &w, &h,
                                        &ch, 4);
    if (px) {
      // glTF's uv (0, 0) is the image's top-left, which is the first row
      // stb_image returns: no flip.
      glGenTextures(1, &base_texture_);
      glBindTexture(GL_TEXTURE_2D, base_texture_);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, px);
      glGenerateMipmap(GL_TEXTURE_2D);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glBindTexture(GL_TEXTURE_2D, 0);
      stbi_image_free(px);
      character_textured_ = true;
    }
  }
  return Status::Ok();
}

void Renderer::begin_frame(int fb_width, int fb_height, const Mat4& view_projection,
                           const Vec3& eye) {
  view_projection_ = view_projection;
  eye_ = eye;
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(0.80f, 0.84f, 0.89f, 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

void Renderer::draw_ground() {
  glUseProgram(ground_);
  set_mat4(ground_, "u_view_projection", view_projection_);
  set_vec3(ground_, "u_eye", eye_);
  set_vec3(ground_, "u_fog", Vec3(0.80f, 0.84f, 0.89f));
  glBindVertexArray(ground_quad_.vao);
  glDrawElements(GL_TRIANGLES, ground_quad_.index_count, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void Renderer::draw_mesh(const GpuMesh& m, const Mat4& model, const Vec4& color, bool skinned) {
  glUseProgram(lit_);
  set_mat4(lit_, "u_view_projection", view_projection_);
  set_mat4(lit_, "u_model", model);
  set_int(lit_, "u_skinned", skinned ? 1 : 0);
  set_int(lit_, "u_shadow_pass", shadow_pass_ ? 1 : 0);
  set_int(lit_, "u_unlit", 0);
  set_int(lit_, "u_textured", skinned && character_textured_ ? 1 : 0);
  set_vec4(lit_, "u_color", color);
  set_vec3(lit_, "u_light_dir", light_dir_);
  set_vec3(lit_, "u_eye", eye_);
  // Planar projection onto y = 3 mm along the light.
  const float h = 0.003f;
  const Vec3 l = light_dir_ / light_dir_.y;
  Mat4 shadow(1.0f);
  shadow[1] = Vec4(-l.x, 0.0f, -l.z, 0.0f);
  shadow[3] = Vec4(l.x * h, h, l.z * h, 1.0f);
  set_mat4(lit_, "u_shadow", shadow);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_BUFFER, bone_texture_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, skinned && character_textured_ ? base_texture_ : 0);
  glBindVertexArray(m.vao);
  glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void Renderer::draw_character(std::span<const Mat4> skin) {
  if (!has_character_mesh() || static_cast<int>(skin.size()) != joint_count_) return;
  glBindBuffer(GL_TEXTURE_BUFFER, bone_buffer_);
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(skin.size_bytes()), skin.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  draw_mesh(character_, Mat4(1.0f), character_color_, true);
}

void Renderer::draw_sphere(const Vec3& c, float r, const Vec4& color) {
  Mat4 m = glm::translate(Mat4(1.0f), c);
  m = glm::scale(m, Vec3(r));
  draw_mesh(sphere_, m, color, false);
}

void Renderer::draw_capsule(const Vec3& a, const Vec3& b, float r, const Vec4& color) {
  const Vec3 d = b - a;
  const float len = glm::length(d);
  if (len > 1e-5f) {
    Mat4 m = glm::translate(Mat4(1.0f), a) * align_y(d / len);
    m = glm::scale(m, Vec3(r, len, r));
    draw_mesh(cylinder_, m, color, false);
  }
  draw_sphere(a, r, color);
  if (len > 1e-5f) draw_sphere(b, r, color);
}

void Renderer::draw_ring(const Vec3& c, float inner, float outer, const Vec4& color) {
  constexpr int kSegments = 48;
  std::vector<Vertex> v;
  v.reserve(2 * (kSegments + 1));
  const Vec3 up(0.0f, 1.0f, 0.0f);
  for (int i = 0; i <= kSegments; ++i) {
    const float a = 2.0f * kPi * i / kSegments;
    const Vec3 d(std::cos(a), 0.0f, std::sin(a));
    v.push_back(vertex(c + d * outer, up));
    v.push_back(vertex(c + d * inner, up));
  }
  glUseProgram(lit_);
  set_mat4(lit_, "u_view_projection", view_projection_);
  set_mat4(lit_, "u_model", Mat4(1.0f));
  set_int(lit_, "u_skinned", 0);
  set_int(lit_, "u_shadow_pass", 0);
  set_int(lit_, "u_unlit", 1);
  set_int(lit_, "u_textured", 0);
  set_vec4(lit_, "u_color", color);
  glBindVertexArray(ribbon_.vao);
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
               GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, static_cast<GLsizei>(v.size()));
  glBindVertexArray(0);
}

void Renderer::draw_ribbon(std::span<const Vec3> pts, float width, const Vec4& color) {
  if (pts.size() < 2) return;
  std::vector<Vertex> v;
  v.reserve(pts.size() * 2);
  const Vec3 up(0.0f, 1.0f, 0.0f);
  auto side_of = [](Vec3 d) {
    Vec2 s(-d.z, d.x);
    const float l = glm::length(s);
    return l > 1e-6f ? s / l : Vec2(1.0f, 0.0f);
  };
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec3 d0 = i > 0 ? pts[i] - pts[i - 1] : pts[1] - pts[0];
    const Vec3 d1 = i + 1 < pts.size() ? pts[i + 1] - pts[i] : d0;
    Vec2 s = side_of(d0) + side_of(d1);
    s = glm::length(s) > 1e-6f ? glm::normalize(s) : side_of(d0);
    const Vec3 o = Vec3(s.x, 0.0f, s.y) * (0.5f * width);
    v.push_back(vertex(pts[i] + o, up));
    v.push_back(vertex(pts[i] - o, up));
  }
  glUseProgram(lit_);
  set_mat4(lit_, "u_view_projection", view_projection_);
  set_mat4(lit_, "u_model", Mat4(1.0f));
  set_int(lit_, "u_skinned", 0);
  set_int(lit_, "u_shadow_pass", 0);
  set_int(lit_, "u_unlit", 1);
  set_int(lit_, "u_textured", 0);
  set_vec4(lit_, "u_color", color);
  glBindVertexArray(ribbon_.vao);
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
               GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, static_cast<GLsizei>(v.size()));
  glBindVertexArray(0);
}

void Renderer::begin_shadows() {
  shadow_pass_ = true;
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 0, 0xFF);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1.0f, -1.0f);
}

void Renderer::end_shadows() {
  shadow_pass_ = false;
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glDisable(GL_POLYGON_OFFSET_FILL);
}

void Renderer::begin_translucent() {
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
}

void Renderer::end_translucent() {
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

void Renderer::set_xray(bool on) {
  if (on) glDisable(GL_DEPTH_TEST);
  else glEnable(GL_DEPTH_TEST);
}

void Renderer::clear_depth() { glClear(GL_DEPTH_BUFFER_BIT); }

void Renderer::set_color_write(bool on) {
  const GLboolean b = on ? GL_TRUE : GL_FALSE;
  glColorMask(b, b, b, b);
}

GLenum Renderer::check_error() {
  GLenum first = GL_NO_ERROR;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError())
    if (first == GL_NO_ERROR) first = e;
  return first;
}

}  // namespace gait::sample
