#include "ui/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "ui/gl.h"

namespace tb {
namespace {

constexpr int kShadowSize = 1024;

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model, u_view, u_proj, u_light;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_light;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_world = w.xyz;
  v_normal = mat3(u_model) * a_normal;  // rigid transforms (and uniform scale): no inverse-transpose needed
  v_light = u_light * w;
  gl_Position = u_proj * u_view * w;
}
)";

// Blinn-Phong with a hemisphere ambient term and soft shadows. The ground
// reuses it with a procedural grid (GRID 1). Each variant is its own program
// (GRID and SHADOW fixed at compile time): a software rasteriser runs both
// sides of a branch under a mask, so a run-time switch would pay for the
// grid and the shadow taps on every pixel of every object.
const char* kMeshFsBody = R"(
in vec3 v_world;
in vec3 v_normal;
in vec4 v_light;
uniform vec4 u_color;
uniform vec3 u_light_dir;   // towards the scene
uniform vec3 u_eye;
uniform sampler2DShadow u_shadow;
uniform float u_highlight;
out vec4 frag;

float shadowFactor(vec3 n, vec3 l) {
#if SHADOW
  vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;
  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0 || p.z > 1.0) return 1.0;
  float bias = max(0.0025 * (1.0 - dot(n, l)), 0.0006);
  // one tap: the hardware's 2x2 bilinear comparison softens the edge
  return texture(u_shadow, vec3(p.xy, p.z - bias));
#else
  return 1.0;
#endif
}

void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;
  vec3 l = normalize(-u_light_dir);
  vec3 base = u_color.rgb;
  float spec = 0.0;
#if GRID
  // 10 cm minor and 1 m major lines, anti-aliased with screen-space derivatives
  vec2 c = v_world.xy;
  vec2 g1 = abs(fract(c / 0.1 - 0.5) - 0.5) / fwidth(c / 0.1);
  vec2 g2 = abs(fract(c - 0.5) - 0.5) / fwidth(c);
  float minor = 1.0 - min(min(g1.x, g1.y), 1.0);
  float major = 1.0 - min(min(g2.x, g2.y), 1.0);
  float fade = clamp(1.0 - length(c) / 12.0, 0.0, 1.0);
  base = mix(base, vec3(0.42, 0.45, 0.50), minor * 0.35 * fade);
  base = mix(base, vec3(0.62, 0.66, 0.72), major * 0.7 * fade);
#else
  // Blinn-Phong highlight, exponent 48 by repeated squaring (cheap on software rasterisers)
  float nh = max(dot(n, normalize(l + v)), 0.0);
  float p2 = nh * nh, p4 = p2 * p2, p8 = p4 * p4, p16 = p8 * p8, p32 = p16 * p16;
  spec = p32 * p16 * 0.25;
#endif
  float sh = shadowFactor(n, l);
  float diff = max(dot(n, l), 0.0);
  float hemi = 0.5 + 0.5 * n.z;
  vec3 ambient = base * mix(vec3(0.18, 0.17, 0.16), vec3(0.34, 0.36, 0.40), hemi);
  vec3 col = ambient + sh * (base * diff * vec3(1.0, 0.97, 0.92) * 0.85 + vec3(spec));
#if !GRID
  col = mix(col, vec3(1.0, 0.85, 0.3), u_highlight * 0.35);
#endif
  frag = vec4(col, u_color.a);
}
)";

std::string MeshFs(bool grid, bool shadow) {
  return std::string("#version 330 core\n#define GRID ") + (grid ? "1" : "0") + "\n#define SHADOW " +
         (shadow ? "1" : "0") + "\n" + kMeshFsBody;
}

const char* kDepthVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_model, u_light;
void main() { gl_Position = u_light * u_model * vec4(a_pos, 1.0); }
)";
const char* kDepthFs = R"(#version 330 core
void main() {}
)";

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_view, u_proj;
out vec4 v_color;
void main() { v_color = a_color; gl_Position = u_proj * u_view * vec4(a_pos, 1.0); }
)";
const char* kLineFs = R"(#version 330 core
in vec4 v_color;
out vec4 frag;
void main() { frag = v_color; }
)";

const char* kBgVs = R"(#version 330 core
out float v_t;
void main() {
  vec2 p = vec2((gl_VertexID & 1) * 2.0 - 1.0, (gl_VertexID >> 1) * 2.0 - 1.0);
  v_t = p.y * 0.5 + 0.5;
  gl_Position = vec4(p, 1.0, 1.0);  // on the far plane: drawn where nothing else is
}
)";
const char* kBgFs = R"(#version 330 core
in float v_t;
uniform vec3 u_top, u_bottom;
out vec4 frag;
void main() { frag = vec4(mix(u_bottom, u_top, v_t), 1.0); }
)";

GLuint Compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compile failed: ") + log);
  }
  return s;
}

GLuint LinkProgram(const char* vs, const char* fs) {
  GLuint p = glCreateProgram();
  GLuint a = Compile(GL_VERTEX_SHADER, vs), b = Compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, a);
  glAttachShader(p, b);
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader link failed: ") + log);
  }
  glDeleteShader(a);
  glDeleteShader(b);
  return p;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
};

GpuMesh Upload(const MeshData& m) {
  GpuMesh g;
  std::vector<float> interleaved;
  interleaved.reserve(m.positions.size() * 6);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const auto& p = m.positions[i];
    const auto& n = i < m.normals.size() ? m.normals[i] : Eigen::Vector3f(0, 0, 1);
    interleaved.insert(interleaved.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
  }
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)), interleaved.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &g.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(uint32_t)), m.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  g.count = GLsizei(m.indices.size());
  return g;
}

// A kShadowSize^2 depth texture and a framebuffer with only it attached;
// `compare`: filtered depth comparisons for a sampler2DShadow.
void MakeDepthTarget(bool compare, GLuint* tex, GLuint* fbo) {
  glGenTextures(1, tex);
  glBindTexture(GL_TEXTURE_2D, *tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, kShadowSize, kShadowSize, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, compare ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, compare ? GL_LINEAR : GL_NEAREST);
  if (compare) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenFramebuffers(1, fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, *tex, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
}

Eigen::Matrix4f Ortho(float r, float n, float f) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = 1 / r;
  m(1, 1) = 1 / r;
  m(2, 2) = -2 / (f - n);
  m(2, 3) = -(f + n) / (f - n);
  return m;
}

}  // namespace

struct Renderer::Impl {
  GLuint mesh_prog[2] = {0, 0}, ground_prog[2] = {0, 0};  // [without, with shadows]
  GLuint depth_prog = 0, line_prog = 0, bg_prog = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  GLuint line_vao = 0, line_vbo = 0, empty_vao = 0;
  std::vector<GpuMesh> gpu;     // index = mesh id
  const MeshLibrary* uploaded_for = nullptr;
  uint64_t uploaded_generation = 0;
  GpuMesh ground;
  std::vector<float> line_scratch;
  // The shadow map is the depth of the still casters (kept in base_tex while
  // they and the light stay put) with the moving ones drawn on top: a robot
  // moving over a bed redraws only the robot. Depth is the nearest fragment
  // whatever the order, so the map is the one a single pass would draw.
  GLuint base_fbo = 0, base_tex = 0;
  // per caster of the last frame: its item index, mesh id and model matrix
  std::vector<float> last_casters, casters;
  std::vector<uint8_t> moving;          // per caster of this frame
  Eigen::Matrix4f base_light = Eigen::Matrix4f::Zero();
  std::vector<float> base_casters;      // the still casters base_tex holds (as last_casters)
  bool base_valid = false, map_valid = false;
  int base_draws = 0, map_draws = 0;    // passes drawn (for tests)

  static constexpr int kCasterFloats = 18;
  void collectCasters(const DrawList& list) {
    casters.clear();
    for (size_t i = 0; i < list.items.size(); ++i) {
      const DrawItem& it = list.items[i];
      if (!castsShadow(it)) continue;
      casters.push_back(float(i));
      casters.push_back(float(it.mesh));
      casters.insert(casters.end(), it.model.data(), it.model.data() + 16);
    }
    // a caster moves if it was not the same item at the same pose last frame
    const size_t n = casters.size() / kCasterFloats;
    moving.assign(n, 1);
    if (last_casters.size() == casters.size())
      for (size_t c = 0; c < n; ++c)
        moving[c] = !std::equal(casters.begin() + long(c * kCasterFloats),
                                casters.begin() + long((c + 1) * kCasterFloats),
                                last_casters.begin() + long(c * kCasterFloats));
  }
  void drawCasters(const DrawList& list, const Eigen::Matrix4f& light, bool moving_ones) {
    glUseProgram(depth_prog);
    glUniformMatrix4fv(loc(depth_prog, "u_light"), 1, GL_FALSE, light.data());
    for (size_t c = 0; c < moving.size(); ++c) {
      if (bool(moving[c]) != moving_ones) continue;
      const DrawItem& it = list.items[size_t(casters[c * kCasterFloats])];
      glUniformMatrix4fv(loc(depth_prog, "u_model"), 1, GL_FALSE, it.model.data());
      glBindVertexArray(gpu[size_t(it.mesh)].vao);
      glDrawElements(GL_TRIANGLES, gpu[size_t(it.mesh)].count, GL_UNSIGNED_INT, nullptr);
    }
  }
  // Brings the shadow map up to date for `list` under `light`.
  void updateShadowMap(const DrawList& list, const Eigen::Matrix4f& light) {
    collectCasters(list);
    bool any_moving = false;
    for (uint8_t m : moving) any_moving = any_moving || m;
    // the still casters as a key: their entries, in order
    still_key.clear();
    for (size_t c = 0; c < moving.size(); ++c)
      if (!moving[c])
        still_key.insert(still_key.end(), casters.begin() + long(c * kCasterFloats),
                         casters.begin() + long((c + 1) * kCasterFloats));
    const bool base_same = base_valid && light == base_light && still_key == base_casters;
    if (!(base_same && map_valid && !any_moving && !map_has_moving)) {
      glViewport(0, 0, kShadowSize, kShadowSize);
      glDisable(GL_SCISSOR_TEST);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
      glDisable(GL_CULL_FACE);
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.5f, 2.0f);
      if (!base_same) {
        glBindFramebuffer(GL_FRAMEBUFFER, base_fbo);
        glClear(GL_DEPTH_BUFFER_BIT);
        drawCasters(list, light, false);
        base_casters.swap(still_key);
        base_light = light;
        base_valid = true;
        ++base_draws;
      }
      glBindFramebuffer(GL_READ_FRAMEBUFFER, base_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_fbo);
      glBlitFramebuffer(0, 0, kShadowSize, kShadowSize, 0, 0, kShadowSize, kShadowSize, GL_DEPTH_BUFFER_BIT,
                        GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
      if (any_moving) drawCasters(list, light, true);
      glDisable(GL_POLYGON_OFFSET_FILL);
      map_valid = true;
      map_has_moving = any_moving;
      ++map_draws;
    }
    last_casters.swap(casters);  // allocation-free once the lists have their size
  }
  std::vector<float> still_key;
  bool map_has_moving = false;

  bool castsShadow(const DrawItem& it) const {
    return it.mesh >= 0 && it.mesh < int(gpu.size()) && it.color[3] >= 0.5f;
  }

  // Uniform locations by program and name, found by the name's address
  // first (the names are literals): no string is built per draw.
  struct Loc {
    GLuint prog;
    const char* name;
    GLint loc;
  };
  std::vector<Loc> locs;
  GLint loc(GLuint prog, const char* name) {
    for (const Loc& l : locs)
      if (l.prog == prog && l.name == name) return l.loc;
    GLint l = -1;
    bool known = false;
    for (const Loc& e : locs)
      if (e.prog == prog && std::strcmp(e.name, name) == 0) l = e.loc, known = true;
    if (!known) l = glGetUniformLocation(prog, name);
    locs.push_back({prog, name, l});
    return l;
  }

  void sync(const MeshLibrary& lib) {
    if (uploaded_for != &lib) {
      for (auto& g : gpu) {
        glDeleteVertexArrays(1, &g.vao);
        glDeleteBuffers(1, &g.vbo);
        glDeleteBuffers(1, &g.ebo);
      }
      gpu.clear();
      uploaded_for = &lib;
      uploaded_generation = 0;
      base_valid = map_valid = false;
    }
    if (uploaded_generation == lib.generation()) return;
    for (int id = int(gpu.size()); id < lib.size(); ++id) gpu.push_back(Upload(lib.mesh(id)));
    uploaded_generation = lib.generation();
    base_valid = map_valid = false;
  }

  void drawLines(const std::vector<DrawLine>& lines, const Eigen::Matrix4f& view, const Eigen::Matrix4f& proj) {
    if (lines.empty()) return;
    line_scratch.clear();
    for (const DrawLine& l : lines)
      for (const Eigen::Vector3f& p : {l.a, l.b})
        line_scratch.insert(line_scratch.end(), {p.x(), p.y(), p.z(), l.color[0], l.color[1], l.color[2], l.color[3]});
    glUseProgram(line_prog);
    glUniformMatrix4fv(loc(line_prog, "u_view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(loc(line_prog, "u_proj"), 1, GL_FALSE, proj.data());
    glBindVertexArray(line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(line_scratch.size() * sizeof(float)), line_scratch.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_LINES, 0, GLsizei(lines.size() * 2));
    glBindVertexArray(0);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  for (int shadow = 0; shadow < 2; ++shadow) {
    r.mesh_prog[shadow] = LinkProgram(kMeshVs, MeshFs(false, shadow == 1).c_str());
    r.ground_prog[shadow] = LinkProgram(kMeshVs, MeshFs(true, shadow == 1).c_str());
  }
  r.depth_prog = LinkProgram(kDepthVs, kDepthFs);
  r.line_prog = LinkProgram(kLineVs, kLineFs);
  r.bg_prog = LinkProgram(kBgVs, kBgFs);

  MakeDepthTarget(true, &r.shadow_tex, &r.shadow_fbo);  // sampled with comparisons
  MakeDepthTarget(false, &r.base_tex, &r.base_fbo);    // the still casters' depth, blitted into it
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  glGenVertexArrays(1, &r.line_vao);
  glBindVertexArray(r.line_vao);
  glGenBuffers(1, &r.line_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, r.line_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  glGenVertexArrays(1, &r.empty_vao);
  r.ground = Upload(MakePlane(20.0));
}

Renderer::~Renderer() {
  Impl& r = *impl_;
  for (auto& g : r.gpu) {
    glDeleteVertexArrays(1, &g.vao);
    glDeleteBuffers(1, &g.vbo);
    glDeleteBuffers(1, &g.ebo);
  }
  glDeleteVertexArrays(1, &r.ground.vao);
  glDeleteBuffers(1, &r.ground.vbo);
  glDeleteBuffers(1, &r.ground.ebo);
  glDeleteVertexArrays(1, &r.line_vao);
  glDeleteVertexArrays(1, &r.empty_vao);
  glDeleteBuffers(1, &r.line_vbo);
  glDeleteFramebuffers(1, &r.shadow_fbo);
  glDeleteTextures(1, &r.shadow_tex);
  glDeleteFramebuffers(1, &r.base_fbo);
  glDeleteTextures(1, &r.base_tex);
  for (GLuint p : {r.mesh_prog[0], r.mesh_prog[1], r.ground_prog[0], r.ground_prog[1], r.depth_prog, r.line_prog,
                   r.bg_prog})
    glDeleteProgram(p);
}

void Renderer::render(const DrawList& list, const MeshLibrary& meshes, const OrbitCamera& camera,
                      const RenderSettings& s, int x, int y, int w, int h) {
  Impl& r = *impl_;
  if (w <= 0 || h <= 0) return;
  r.sync(meshes);
  GLint prev_fbo = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);

  // light frustum: an orthographic box around the scene sphere, deep enough
  // to hold the ground (z = 0) under it, where the shadows fall: a scene
  // standing above the ground (Zeno's arm at 0.4-0.9 m) had the ground beyond
  // the far plane and no shadow on it, only a clipped sliver. A caster's
  // shadow has the caster's light-space x, y, so the box's width is enough.
  Eigen::Vector3f ld = s.light_direction.normalized().cast<float>();
  Eigen::Vector3f c = s.scene_center.cast<float>();
  float rad = float(s.scene_radius);
  const float down = std::max(std::abs(ld.z()), 0.2f), across = ld.head<2>().norm();
  const float far = std::max(4 * rad, 2 * rad + (std::max(c.z(), 0.0f) + 1.5f * rad * across) / down + 0.1f * rad);
  Eigen::Matrix4f light = Ortho(rad, 0.01f, far) * LookAtMatrix((c - ld * 2 * rad).cast<double>(), c.cast<double>());

  if (s.shadows) {
    r.updateShadowMap(list, light);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  }

  glViewport(x, y, w, h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, w, h);
  glClearColor(s.clear_bottom.x(), s.clear_bottom.y(), s.clear_bottom.z(), 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  Eigen::Matrix4f view = camera.view();
  Eigen::Matrix4f proj = camera.projection(double(w) / double(h));
  Eigen::Vector3f eye = camera.eye().cast<float>();
  const int shadow = s.shadows ? 1 : 0;
  const GLuint p = r.mesh_prog[shadow], ground = r.ground_prog[shadow];
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, r.shadow_tex);
  for (GLuint prog : {ground, p}) {  // ends with the objects' program in use
    glUseProgram(prog);
    glUniformMatrix4fv(r.loc(prog, "u_view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(r.loc(prog, "u_proj"), 1, GL_FALSE, proj.data());
    glUniformMatrix4fv(r.loc(prog, "u_light"), 1, GL_FALSE, light.data());
    glUniform3fv(r.loc(prog, "u_light_dir"), 1, ld.data());
    glUniform3fv(r.loc(prog, "u_eye"), 1, eye.data());
    glUniform1i(r.loc(prog, "u_shadow"), 0);
  }

  // opaque items first, then the ground and the background gradient (the
  // early depth test skips what objects hide: on a software rasteriser most of
  // a frame's cost is shading pixels), then transparent items (zones, ghosts)
  // without depth writes
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      if (s.ground_grid) {
        glUseProgram(ground);
        Eigen::Matrix4f id = Eigen::Matrix4f::Identity();
        glUniformMatrix4fv(r.loc(ground, "u_model"), 1, GL_FALSE, id.data());
        Eigen::Vector4f gc(0.30f, 0.32f, 0.35f, 1.0f);
        glUniform4fv(r.loc(ground, "u_color"), 1, gc.data());
        glBindVertexArray(r.ground.vao);
        glDrawElements(GL_TRIANGLES, r.ground.count, GL_UNSIGNED_INT, nullptr);
      }
      // on the far plane, where the depth buffer is still clear
      glDepthFunc(GL_LEQUAL);
      glDepthMask(GL_FALSE);
      glDisable(GL_BLEND);
      glUseProgram(r.bg_prog);
      glUniform3fv(r.loc(r.bg_prog, "u_top"), 1, s.clear_top.data());
      glUniform3fv(r.loc(r.bg_prog, "u_bottom"), 1, s.clear_bottom.data());
      glBindVertexArray(r.empty_vao);
      glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      glDepthFunc(GL_LESS);
      glEnable(GL_BLEND);
      glUseProgram(p);
    }
    glDepthMask(pass == 0 ? GL_TRUE : GL_FALSE);
    // opaque items without blending (alpha 1 would leave the colour as it is)
    if (pass == 0) glDisable(GL_BLEND);
    for (const DrawItem& it : list.items) {
      bool transparent = it.color[3] < 0.999f;
      if (transparent != (pass == 1)) continue;
      if (it.mesh < 0 || it.mesh >= int(r.gpu.size())) continue;
      glUniformMatrix4fv(r.loc(p, "u_model"), 1, GL_FALSE, it.model.data());
      glUniform4fv(r.loc(p, "u_color"), 1, it.color.data());
      glUniform1f(r.loc(p, "u_highlight"), it.highlight ? 1.0f : 0.0f);
      glBindVertexArray(r.gpu[size_t(it.mesh)].vao);
      glDrawElements(GL_TRIANGLES, r.gpu[size_t(it.mesh)].count, GL_UNSIGNED_INT, nullptr);
    }
    if (pass == 0) glEnable(GL_BLEND);
  }
  glDepthMask(GL_TRUE);
  r.drawLines(list.lines, view, proj);
  glDisable(GL_DEPTH_TEST);
  r.drawLines(list.overlay_lines, view, proj);
  glBindVertexArray(0);
  glUseProgram(0);
}

Renderer::ShadowStats Renderer::shadowStats() const { return {impl_->base_draws, impl_->map_draws}; }

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) {
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("offscreen framebuffer incomplete (" + std::to_string(width) + "x" +
                             std::to_string(height) + ")");
}

OffscreenTarget::~OffscreenTarget() {
  glDeleteFramebuffers(1, &fbo_);
  glDeleteRenderbuffers(1, &color_);
  glDeleteRenderbuffers(1, &depth_);
}

void OffscreenTarget::bind() { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

std::vector<uint8_t> OffscreenTarget::readPixels() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  return ReadFramebuffer(0, 0, width_, height_);
}

std::vector<uint8_t> ReadFramebuffer(int x, int y, int w, int h) {
  std::vector<uint8_t> px(size_t(w) * size_t(h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  // flip to top row first
  std::vector<uint8_t> row(size_t(w) * 4);
  for (int r = 0; r < h / 2; ++r) {
    uint8_t* a = px.data() + size_t(r) * w * 4;
    uint8_t* b = px.data() + size_t(h - 1 - r) * w * 4;
    std::copy(a, a + w * 4, row.data());
    std::copy(b, b + w * 4, a);
    std::copy(row.data(), row.data() + w * 4, b);
  }
  return px;
}

}  // namespace tb
