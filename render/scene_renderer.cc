#include "render/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <unordered_map>
#include <vector>

#include "common/error.h"
#include "common/log.h"
#include "common/text.h"
#include "render/gl_context.h"

namespace brhpo::render {
namespace {

constexpr float kPi = 3.14159265358979f;

// ---- Shaders: one lit program for geometry (with an optional procedural grid), one flat
// program for 2-D overlays given in pixels.
const char* const kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view_proj;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
out vec3 v_world;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_view_proj * world;
}
)";

const char* const kMeshFragment = R"(#version 330 core
in vec3 v_normal;
in vec3 v_world;
uniform vec4 u_color;
uniform vec3 u_light_dir;
uniform float u_ambient;
uniform int u_grid;
uniform float u_grid_spacing;
uniform vec2 u_grid_origin;
uniform vec3 u_grid_color;
uniform float u_grid_width;
out vec4 frag_color;
void main() {
  vec3 n = normalize(v_normal);
  float shade = u_ambient + (1.0 - u_ambient) * max(dot(n, u_light_dir), 0.0);
  vec3 base = u_color.rgb;
  if (u_grid == 1) {
    vec2 c = (v_world.xy - u_grid_origin) / u_grid_spacing;
    vec2 w = max(fwidth(c), vec2(1e-6));
    vec2 d = abs(fract(c - 0.5) - 0.5) / w;
    float coverage = clamp(0.5 * u_grid_width + 0.5 - min(d.x, d.y), 0.0, 1.0);
    float cell_px = 1.0 / max(w.x, w.y);
    coverage *= clamp((cell_px - 3.0) / 5.0, 0.0, 1.0);
    base = mix(base, u_grid_color, coverage);
  }
  frag_color = vec4(base * shade, u_color.a);
}
)";

// Overlay vertices carry three distances (px) to the edges of their primitive; a fragment's
// coverage is the smallest, clamped to [0, 1]: a one-pixel anti-aliasing ramp inside every
// edge, with no multisampling needed.
const char* const kOverlayVertex = R"(#version 330 core
layout(location = 0) in vec2 a_pixel;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec3 a_edge;
uniform vec2 u_size;
out vec4 v_color;
out vec3 v_edge;
void main() {
  gl_Position = vec4(a_pixel.x / u_size.x * 2.0 - 1.0, 1.0 - a_pixel.y / u_size.y * 2.0, 0.0, 1.0);
  v_color = a_color;
  v_edge = a_edge;
}
)";

const char* const kOverlayFragment = R"(#version 330 core
in vec4 v_color;
in vec3 v_edge;
out vec4 frag_color;
void main() {
  float coverage = clamp(min(v_edge.x, min(v_edge.y, v_edge.z)), 0.0, 1.0);
  frag_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

// Interleaved vertex: position (3) then normal (3).
struct Vertex {
  float p[3];
  float n[3];
};

void AddVertex(std::vector<Vertex>* v, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  v->push_back(Vertex{{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}});
}

// Unit box [-1, 1]^3.
void MakeBox(std::vector<Vertex>* v, std::vector<uint32_t>* idx) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n(axis) = static_cast<float>(sign);
      const int a = (axis + 1) % 3;
      const int b = (axis + 2) % 3;
      const auto base = static_cast<uint32_t>(v->size());
      const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        Eigen::Vector3f p = n;
        p(a) = c[0];
        p(b) = c[1];
        AddVertex(v, p, n);
      }
      // Counter-clockwise seen from outside.
      if (sign > 0) {
        idx->insert(idx->end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      } else {
        idx->insert(idx->end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
    }
  }
}

// Unit sphere, radius 1, of `stacks` x `slices` quads.
void MakeSphere(std::vector<Vertex>* v, std::vector<uint32_t>* idx, int stacks, int slices) {
  for (int i = 0; i <= stacks; ++i) {
    const float theta = kPi * static_cast<float>(i) / stacks;
    for (int j = 0; j <= slices; ++j) {
      const float phi = 2.0f * kPi * static_cast<float>(j) / slices;
      const Eigen::Vector3f p(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      AddVertex(v, p, p);
    }
  }
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const auto a = static_cast<uint32_t>(i * (slices + 1) + j);
      const auto b = static_cast<uint32_t>((i + 1) * (slices + 1) + j);
      idx->insert(idx->end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
}

// Unit cylinder: radius 1, z in [-1, 1], with caps, of `slices` sides.
void MakeCylinder(std::vector<Vertex>* v, std::vector<uint32_t>* idx, int slices) {
  for (int j = 0; j <= slices; ++j) {
    const float phi = 2.0f * kPi * static_cast<float>(j) / slices;
    const Eigen::Vector3f n(std::cos(phi), std::sin(phi), 0.0f);
    AddVertex(v, Eigen::Vector3f(n.x(), n.y(), -1.0f), n);
    AddVertex(v, Eigen::Vector3f(n.x(), n.y(), 1.0f), n);
  }
  for (int j = 0; j < slices; ++j) {
    const auto a = static_cast<uint32_t>(2 * j);
    idx->insert(idx->end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
  }
  for (int sign = -1; sign <= 1; sign += 2) {
    const Eigen::Vector3f n(0, 0, static_cast<float>(sign));
    const auto centre = static_cast<uint32_t>(v->size());
    AddVertex(v, n, n);
    for (int j = 0; j <= slices; ++j) {
      const float phi = 2.0f * kPi * static_cast<float>(j) / slices;
      AddVertex(v, Eigen::Vector3f(std::cos(phi), std::sin(phi), static_cast<float>(sign)), n);
    }
    for (int j = 0; j < slices; ++j) {
      const auto a = centre + 1 + static_cast<uint32_t>(j);
      if (sign > 0) {
        idx->insert(idx->end(), {centre, a, a + 1});
      } else {
        idx->insert(idx->end(), {centre, a + 1, a});
      }
    }
  }
}

// The floor: a unit square in z = 0, [-1, 1]^2.
void MakeQuad(std::vector<Vertex>* v, std::vector<uint32_t>* idx) {
  const Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  AddVertex(v, Eigen::Vector3f(-1, -1, 0), n);
  AddVertex(v, Eigen::Vector3f(1, -1, 0), n);
  AddVertex(v, Eigen::Vector3f(1, 1, 0), n);
  AddVertex(v, Eigen::Vector3f(-1, 1, 0), n);
  idx->insert(idx->end(), {0u, 1u, 2u, 0u, 2u, 3u});
}

// A triangle mesh of the scene: smooth when it has normals, flat (one normal per face) if not.
void MakeSceneMesh(const SceneMesh& mesh, std::vector<Vertex>* v, std::vector<uint32_t>* idx) {
  const size_t n = mesh.vertices.size();
  for (uint32_t i : mesh.indices) {
    if (i >= n) {
      throw Error("render: mesh index " + std::to_string(i) + " out of range (" +
                  std::to_string(n) + " vertices)");
    }
  }
  if (mesh.indices.size() % 3 != 0) {
    throw Error("render: mesh has " + std::to_string(mesh.indices.size()) +
                " indices, not a multiple of 3");
  }
  if (!mesh.normals.empty() && mesh.normals.size() == n) {
    for (size_t i = 0; i < n; ++i) AddVertex(v, mesh.vertices[i], mesh.normals[i]);
    *idx = mesh.indices;
    return;
  }
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f& a = mesh.vertices[mesh.indices[t]];
    const Eigen::Vector3f& b = mesh.vertices[mesh.indices[t + 1]];
    const Eigen::Vector3f& c = mesh.vertices[mesh.indices[t + 2]];
    Eigen::Vector3f normal = (b - a).cross(c - a);
    normal = normal.norm() > 0 ? normal.normalized() : Eigen::Vector3f::UnitZ();
    const auto base = static_cast<uint32_t>(v->size());
    AddVertex(v, a, normal);
    AddVertex(v, b, normal);
    AddVertex(v, c, normal);
    idx->insert(idx->end(), {base, base + 1, base + 2});
  }
}

float NiceSpacing(float extent) {
  const float target = std::max(extent, 1e-3f) / 30.0f;
  const float decade = std::pow(10.0f, std::floor(std::log10(target)));
  for (float m : {1.0f, 2.0f, 5.0f, 10.0f}) {
    if (m * decade >= target) return m * decade;
  }
  return 10.0f * decade;
}

// Where a legend's axes land in a width x height picture: the origin and the two arrow tips.
// Each arrow points where the camera projects +x and +y, its length clamped to 24 * scale px ..
// a fifth of the picture's smaller side. False when the origin cannot be projected.
bool AxisPixels(const MapLegend& legend, const Camera& camera, int width, int height, float scale,
                Eigen::Vector2f* origin, Eigen::Vector2f* x_tip, Eigen::Vector2f* y_tip) {
  if (!camera.Project(legend.origin, width, height, origin) || !origin->allFinite()) return false;
  const float longest = 0.2f * static_cast<float>(std::min(width, height));
  const float shortest = std::min(24.0f * scale, longest);
  auto tip = [&](const Eigen::Vector3f& axis, Eigen::Vector2f* out) {
    Eigen::Vector2f p;
    if (!camera.Project(legend.origin + legend.axis_length * axis, width, height, &p)) return false;
    Eigen::Vector2f d = p - *origin;
    const float length = d.norm();
    if (!(length > 1e-3f) || !d.allFinite()) return false;
    *out = *origin + std::clamp(length, shortest, longest) / length * d;
    return true;
  };
  return tip(Eigen::Vector3f::UnitX(), x_tip) && tip(Eigen::Vector3f::UnitY(), y_tip);
}

// A top-down picture's scale bar: its ends (px, y down) in the bottom-right corner and its
// length in metres (render/map_legend.h ScaleBarLength).
struct ScaleBar {
  bool valid = false;
  Eigen::Vector2f left = Eigen::Vector2f::Zero(), right = Eigen::Vector2f::Zero();
  float metres = 0.0f;
};
ScaleBar MakeScaleBar(const Camera& camera, int width, int height, float scale) {
  ScaleBar bar;
  Eigen::Vector2f a, b;
  if (!camera.Project(Eigen::Vector3f::Zero(), width, height, &a) ||
      !camera.Project(Eigen::Vector3f::UnitX(), width, height, &b)) {
    return bar;
  }
  const float per_metre = (b - a).norm();
  if (!(per_metre > 1e-6f) || !std::isfinite(per_metre)) return bar;
  bar.metres = ScaleBarLength(static_cast<float>(width) / per_metre);
  bar.right = Eigen::Vector2f(static_cast<float>(width) - 16.0f * scale,
                              static_cast<float>(height) - 10.0f * scale);
  bar.left = bar.right - Eigen::Vector2f(bar.metres * per_metre, 0.0f);
  bar.valid = true;
  return bar;
}

// Text with a white halo, so that it reads on walls, floor and paths alike. `anchor` is the
// text's centre (align 0), its right end (align 1) or its bottom centre (align 2), px.
void HaloText(cv::Mat& mat, const std::string& text, const Eigen::Vector2f& anchor, int align,
              double font_scale, int thickness) {
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
  cv::Point origin(static_cast<int>(std::lround(anchor.x() - 0.5f * size.width)),
                   static_cast<int>(std::lround(anchor.y() + 0.5f * size.height)));
  if (align == 1) origin.x = static_cast<int>(std::lround(anchor.x())) - size.width;
  if (align == 2) origin.y = static_cast<int>(std::lround(anchor.y()));
  cv::putText(mat, text, origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(255, 255, 255),
              thickness + 3, cv::LINE_AA);
  cv::putText(mat, text, origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(20, 20, 25),
              thickness, cv::LINE_AA);
}

// The legend's text, on the finished picture: axis letters, the scale bar's length, goal
// numbers and grid labels.
void DrawLegendText(const MapLegend& legend, const Camera& camera, Image* image) {
  if (image->empty()) return;
  cv::Mat mat(image->height, image->width, CV_8UC3, image->rgb.data());
  const int w = image->width, h = image->height;
  const double font = std::clamp(std::min(w, h) / 1000.0, 0.32, 0.8);
  Eigen::Vector2f o, x, y;
  if (AxisPixels(legend, camera, w, h, 1.0f, &o, &x, &y)) {
    HaloText(mat, "x", x + 9.0f * (x - o).normalized(), 0, 1.2 * font, 1);
    HaloText(mat, "y", y + 9.0f * (y - o).normalized(), 0, 1.2 * font, 1);
  }
  if (legend.scale_bar && camera.orthographic) {
    const ScaleBar bar = MakeScaleBar(camera, w, h, 1.0f);
    if (bar.valid) {
      HaloText(mat, FormatNumber(bar.metres) + " m",
               Eigen::Vector2f(0.5f * (bar.left.x() + bar.right.x()), bar.left.y() - 5.0f), 2, font,
               1);
    }
  }
  for (const MapLegend::Label& label : legend.goal_labels) {
    Eigen::Vector2f p;
    if (!camera.Project(label.position, w, h, &p) || !p.allFinite()) continue;
    HaloText(mat, label.text, p + Eigen::Vector2f(12.0f, -12.0f), 0, 1.6 * font, 2);
  }
  if (!camera.orthographic) return;
  for (const MapLegend::Label& label : legend.column_labels) {
    Eigen::Vector2f p;
    if (!camera.Project(label.position, w, h, &p) || !p.allFinite()) continue;
    HaloText(mat, label.text, p - Eigen::Vector2f(0.0f, 4.0f), 2, font, 1);
  }
  for (const MapLegend::Label& label : legend.row_labels) {
    Eigen::Vector2f p;
    if (!camera.Project(label.position, w, h, &p) || !p.allFinite()) continue;
    HaloText(mat, label.text, p - Eigen::Vector2f(5.0f, 0.0f), 1, font, 1);
  }
}

}  // namespace

int DefaultMsaa(CameraKind camera) { return camera == CameraKind::kTop ? 1 : 4; }

Eigen::Vector3f LightDirection() { return Eigen::Vector3f(0.35f, 0.25f, 1.0f).normalized(); }

float ShadeFactor(const Eigen::Vector3f& normal) {
  return kAmbient + (1.0f - kAmbient) * std::max(normal.dot(LightDirection()), 0.0f);
}

struct SceneRenderer::Impl {
  GlContext context;
  const GlApi& gl = context.gl();

  struct Geometry {
    GLuint vao = 0;
    GLuint vbo = 0;
    GLuint ebo = 0;
    GLsizei count = 0;
  };
  Geometry box, sphere, cylinder, quad;
  // Coarser spheres and cylinders for shapes that cover few pixels (an ant's legs seen from
  // above): the same silhouette to within a fraction of a pixel, an eighth of the triangles.
  Geometry small_sphere, small_cylinder;
  static constexpr float kSmallShapePx = 6.0f;  // projected radius below which they are used
  Eigen::Matrix4f view_proj = Eigen::Matrix4f::Identity();  // of the frame being drawn
  float px_per_ndc = 1.0f;                                  // fb_height / 2
  struct CachedMesh {
    std::shared_ptr<const SceneMesh> keep;  // keeps the pointer key valid
    Geometry geometry;
  };
  std::unordered_map<const SceneMesh*, CachedMesh> meshes;

  GLuint mesh_program = 0;
  GLint u_model = -1, u_view_proj = -1, u_normal_matrix = -1, u_color = -1, u_light_dir = -1,
        u_ambient = -1, u_grid = -1, u_grid_spacing = -1, u_grid_origin = -1, u_grid_color = -1,
        u_grid_width = -1;
  GLuint overlay_program = 0;
  GLint u_size = -1;
  // Two vertex buffers for overlays: `dynamic` is refilled every frame (legend under the path,
  // subgoals and head over it); `path` holds the polyline and only grows while a video's
  // frames extend the same path (PathCache).
  GLuint overlay_vao = 0, overlay_vbo = 0;
  GLuint path_vao = 0, path_vbo = 0;
  size_t path_capacity = 0;  // vertices the path buffer holds
  size_t path_uploaded = 0;  // vertices of `path_vertices` already in it

  int fb_width = 0, fb_height = 0;  // internal size (output x supersample)
  int samples = 1;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0, resolve_depth = 0;

  // ---- The static layer: floor, goal marker and the opaque visuals that did not change since
  // the previous frame, drawn once into their own framebuffer (colour and depth, `samples`
  // samples) and copied into each following frame before the visuals that move are drawn. It
  // is kept while the camera, floor, bounds, goal and those visuals stay exactly the same.
  struct LayerKey {
    Eigen::Matrix4f view_proj = Eigen::Matrix4f::Zero();
    float floor_height = 0.0f;
    Eigen::Vector3f bounds_min = Eigen::Vector3f::Zero(), bounds_max = Eigen::Vector3f::Zero();
    bool has_goal = false;
    Eigen::Vector3f goal = Eigen::Vector3f::Zero();
    bool operator==(const LayerKey& o) const {
      return view_proj == o.view_proj && floor_height == o.floor_height &&
             bounds_min == o.bounds_min && bounds_max == o.bounds_max && has_goal == o.has_goal &&
             goal == o.goal;
    }
  };
  bool cache_static = true;
  GLuint layer_fbo = 0, layer_color = 0, layer_depth = 0;
  bool layer_valid = false;
  LayerKey layer_key;
  std::vector<char> in_layer;              // (visuals) 1 = drawn in the layer
  std::vector<SceneVisual> layer_visuals;  // (visuals) as they were when the layer was drawn
  bool previous_valid = false;
  LayerKey previous_key;
  std::vector<SceneVisual> previous;  // the previous frame's visuals

  static bool Same(const SceneVisual& a, const SceneVisual& b) {
    return a.kind == b.kind && a.half_extents == b.half_extents && a.radius == b.radius &&
           a.half_length == b.half_length && a.mesh == b.mesh && a.rgba == b.rgba &&
           a.pose.matrix() == b.pose.matrix() && a.name == b.name;
  }
  bool LayerMatches(const Scene& scene, const LayerKey& key) const {
    if (!layer_valid || !(key == layer_key) || scene.visuals.size() != layer_visuals.size()) {
      return false;
    }
    for (size_t i = 0; i < scene.visuals.size(); ++i) {
      if (in_layer[i] && !Same(scene.visuals[i], layer_visuals[i])) return false;
    }
    return true;
  }
  // Chooses the layer's visuals (opaque, unchanged since the previous frame); false when there
  // is no previous frame of the same camera and visual count to compare with.
  bool ChooseLayer(const Scene& scene, const LayerKey& key) {
    if (!previous_valid || !(key == previous_key) || previous.size() != scene.visuals.size()) {
      return false;
    }
    in_layer.assign(scene.visuals.size(), 0);
    for (size_t i = 0; i < scene.visuals.size(); ++i) {
      const SceneVisual& v = scene.visuals[i];
      in_layer[i] = v.rgba.w() >= 1.0f && Same(v, previous[i]) ? 1 : 0;
    }
    layer_visuals = scene.visuals;
    layer_key = key;
    layer_valid = true;
    return true;
  }
  void MakeLayerFramebuffer() {
    if (layer_fbo) return;
    MakeColorDepthFramebuffer(samples > 1 ? samples : 0, &layer_fbo, &layer_color, &layer_depth,
                              "static layer");
  }

  struct OverlayVertex {
    float x, y;        // px of the internal framebuffer, y down
    float r, g, b, a;  // colour
    float e0, e1, e2;  // distances to the primitive's edges, px (kNoEdge: none)
  };
  std::vector<OverlayVertex> under;          // legend, drawn before the path
  std::vector<OverlayVertex> over;           // subgoals and head, drawn after it
  std::vector<OverlayVertex> path_vertices;  // the polyline
  // What path_vertices was built from, so that the next frame appends only the new points.
  struct PathCache {
    std::vector<Eigen::Vector3f> points;  // (n) world
    std::vector<Eigen::Vector3f> colors;  // (n)
    Eigen::Matrix4f view_proj = Eigen::Matrix4f::Zero();
    float half_width = -1.0f;
    bool have_prev = false;  // the last point projected to `prev`
    Eigen::Vector2f prev = Eigen::Vector2f::Zero();
  } path_cache;
  bool cache_path = true;
  std::vector<uint8_t> readback;  // (fb_height * fb_width * 4) RGBA, bottom-up
  Image big;                      // supersampled frame before averaging

  GLuint Compile(GLenum type, const char* source) {
    const GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
      gl.DeleteShader(shader);
      throw Error(std::string("render: shader compilation failed: ") + log);
    }
    return shader;
  }

  GLuint Link(const char* vertex, const char* fragment) {
    const GLuint vs = Compile(GL_VERTEX_SHADER, vertex);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, fragment);
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.GetProgramInfoLog(program, sizeof(log), nullptr, log);
      throw Error(std::string("render: shader linking failed: ") + log);
    }
    return program;
  }

  Geometry Upload(const std::vector<Vertex>& v, const std::vector<uint32_t>& idx) {
    Geometry g;
    gl.GenVertexArrays(1, &g.vao);
    gl.BindVertexArray(g.vao);
    gl.GenBuffers(1, &g.vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
                  GL_STATIC_DRAW);
    gl.GenBuffers(1, &g.ebo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(uint32_t)),
                  idx.data(), GL_STATIC_DRAW);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                           reinterpret_cast<void*>(3 * sizeof(float)));
    gl.EnableVertexAttribArray(1);
    gl.BindVertexArray(0);
    g.count = static_cast<GLsizei>(idx.size());
    return g;
  }

  void Release(Geometry* g) {
    if (g->vao) gl.DeleteVertexArrays(1, &g->vao);
    if (g->vbo) gl.DeleteBuffers(1, &g->vbo);
    if (g->ebo) gl.DeleteBuffers(1, &g->ebo);
    *g = Geometry{};
  }

  template <typename Maker>
  Geometry Build(Maker maker) {
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    maker(&v, &idx);
    return Upload(v, idx);
  }

  void MakeFramebuffers(const RenderOptions& options) {
    fb_width = options.width * options.supersample;
    fb_height = options.height * options.supersample;
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (fb_width > max_size || fb_height > max_size) {
      throw Error("render: " + std::to_string(fb_width) + "x" + std::to_string(fb_height) +
                  " (size x supersample) exceeds the driver's limit of " +
                  std::to_string(max_size));
    }
    samples = options.msaa_samples;
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (samples > max_samples) {
      LogWarn("render: " + std::to_string(samples) + " MSAA samples requested, driver allows " +
              std::to_string(max_samples) + "; using " + std::to_string(max_samples));
      samples = max_samples;
    }
    // The single-sample target we read back (and draw into when MSAA is off).
    MakeColorDepthFramebuffer(0, &resolve_fbo, &resolve_color, &resolve_depth, "single-sample");
    if (samples > 1) {
      MakeColorDepthFramebuffer(samples, &msaa_fbo, &msaa_color, &msaa_depth,
                                std::to_string(samples) + "x multisample");
    }
    readback.resize(static_cast<size_t>(fb_width) * fb_height * 4);
  }

  // A framebuffer of fb_width x fb_height with an RGBA8 colour and a 24-bit depth renderbuffer
  // of `n` samples (0: single-sample), bound; `what` names it if it is incomplete.
  void MakeColorDepthFramebuffer(GLsizei n, GLuint* fbo, GLuint* color, GLuint* depth,
                                 const std::string& what) {
    gl.GenFramebuffers(1, fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, *fbo);
    gl.GenRenderbuffers(1, color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, *color);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_RGBA8, fb_width, fb_height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *color);
    gl.GenRenderbuffers(1, depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, *depth);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_DEPTH_COMPONENT24, fb_width,
                                      fb_height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, *depth);
    CheckFramebuffer(what);
  }
  void CheckFramebuffer(const std::string& what) {
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("render: the " + what + " framebuffer is incomplete (status 0x" + [status] {
        char buf[16];
        std::snprintf(buf, sizeof(buf), "%x", status);
        return std::string(buf);
      }() + ")");
    }
  }

  const Geometry& MeshGeometry(const std::shared_ptr<const SceneMesh>& mesh) {
    auto it = meshes.find(mesh.get());
    if (it != meshes.end()) return it->second.geometry;
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    MakeSceneMesh(*mesh, &v, &idx);
    CachedMesh cached{mesh, Upload(v, idx)};
    return meshes.emplace(mesh.get(), std::move(cached)).first->second.geometry;
  }

  void Draw(const Geometry& g, const Eigen::Matrix4f& model, const Eigen::Vector4f& rgba) {
    const Eigen::Matrix3f normal_matrix = model.topLeftCorner<3, 3>().inverse().transpose();
    gl.UniformMatrix4fv(u_model, 1, GL_FALSE, model.data());
    gl.UniformMatrix3fv(u_normal_matrix, 1, GL_FALSE, normal_matrix.data());
    gl.Uniform4fv(u_color, 1, rgba.data());
    gl.BindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
  }

  static Eigen::Matrix4f Scaled(const Eigen::Isometry3f& pose, const Eigen::Vector3f& scale) {
    Eigen::Matrix4f m = pose.matrix();
    m.block<3, 1>(0, 0) *= scale.x();
    m.block<3, 1>(0, 1) *= scale.y();
    m.block<3, 1>(0, 2) *= scale.z();
    return m;
  }

  // The radius, in framebuffer pixels, of a sphere of `radius` m at `centre` (projected at its
  // centre's depth; the larger of the two for an orthographic camera).
  float ProjectedRadius(const Eigen::Vector3f& centre, float radius) const {
    const Eigen::Vector4f clip = view_proj * centre.homogeneous();
    if (!(clip.w() > 1e-6f)) return 1e9f;  // behind or at the eye: draw it finely
    const float scale = std::max(std::abs(view_proj(0, 0)) + std::abs(view_proj(0, 1)),
                                 std::abs(view_proj(1, 1)) + std::abs(view_proj(1, 0)));
    return radius * scale * px_per_ndc / clip.w();
  }
  const Geometry& SphereFor(const Eigen::Vector3f& centre, float radius) const {
    return ProjectedRadius(centre, radius) < kSmallShapePx ? small_sphere : sphere;
  }
  const Geometry& CylinderFor(const SceneVisual& v) const {
    const float extent = std::max(v.radius, v.half_length);
    return ProjectedRadius(v.pose.translation(), extent) < kSmallShapePx ? small_cylinder
                                                                         : cylinder;
  }

  void DrawVisual(const SceneVisual& v) {
    switch (v.kind) {
      case ShapeKind::kBox:
        Draw(box, Scaled(v.pose, v.half_extents), v.rgba);
        break;
      case ShapeKind::kSphere:
        Draw(SphereFor(v.pose.translation(), v.radius),
             Scaled(v.pose, Eigen::Vector3f::Constant(v.radius)), v.rgba);
        break;
      case ShapeKind::kCylinder:
        Draw(CylinderFor(v), Scaled(v.pose, Eigen::Vector3f(v.radius, v.radius, v.half_length)),
             v.rgba);
        break;
      case ShapeKind::kCapsule: {
        // A cylinder and two spheres at its ends (scaling one mesh would squash the caps).
        Draw(CylinderFor(v), Scaled(v.pose, Eigen::Vector3f(v.radius, v.radius, v.half_length)),
             v.rgba);
        for (float sign : {-1.0f, 1.0f}) {
          Eigen::Isometry3f end = v.pose;
          end.translate(Eigen::Vector3f(0, 0, sign * v.half_length));
          Draw(SphereFor(end.translation(), v.radius),
               Scaled(end, Eigen::Vector3f::Constant(v.radius)), v.rgba);
        }
        break;
      }
      case ShapeKind::kMesh:
        if (!v.mesh) throw Error("render: visual '" + v.name + "' is a mesh without mesh data");
        Draw(MeshGeometry(v.mesh), v.pose.matrix(), v.rgba);
        break;
    }
  }

  // ---- Overlay geometry, in pixels of the internal framebuffer. Primitives are grown by half
  // a pixel so that the coverage ramp (kOverlayFragment) is centred on their true edges.
  static constexpr float kNoEdge = 1e4f;

  static void PushVertex(std::vector<OverlayVertex>* out, const Eigen::Vector2f& p,
                         const Eigen::Vector4f& c, float e0 = kNoEdge, float e1 = kNoEdge,
                         float e2 = kNoEdge) {
    out->push_back(OverlayVertex{p.x(), p.y(), c(0), c(1), c(2), c(3), e0, e1, e2});
  }

  // A band of half-width hw from a to b (colours ca, cb), its long sides anti-aliased; with
  // `caps` it reaches hw past both ends (square caps, for outlines that meet at corners).
  static void PushSegment(std::vector<OverlayVertex>* out, Eigen::Vector2f a, Eigen::Vector2f b,
                          const Eigen::Vector4f& ca, const Eigen::Vector4f& cb, float hw,
                          bool caps) {
    Eigen::Vector2f d = b - a;
    const float length = d.norm();
    if (!(length > 1e-4f)) return;
    d /= length;
    if (caps) {
      a -= hw * d;
      b += hw * d;
    }
    const float h = hw + 0.5f;
    const Eigen::Vector2f n = h * Eigen::Vector2f(-d.y(), d.x());
    const float w = 2.0f * h;
    PushVertex(out, a + n, ca, 0.0f, w);
    PushVertex(out, a - n, ca, w, 0.0f);
    PushVertex(out, b + n, cb, 0.0f, w);
    PushVertex(out, b + n, cb, 0.0f, w);
    PushVertex(out, a - n, ca, w, 0.0f);
    PushVertex(out, b - n, cb, w, 0.0f);
  }

  // A filled disc, its rim anti-aliased; more segments for larger discs.
  static void PushDisc(std::vector<OverlayVertex>* out, const Eigen::Vector2f& centre, float radius,
                       const Eigen::Vector4f& color) {
    const float r = radius + 0.5f;
    const int segments = std::clamp(static_cast<int>(2.0f * r), 8, 32);
    for (int i = 0; i < segments; ++i) {
      const float a0 = 2.0f * kPi * static_cast<float>(i) / segments;
      const float a1 = 2.0f * kPi * static_cast<float>(i + 1) / segments;
      PushVertex(out, centre, color, r);
      PushVertex(out, centre + r * Eigen::Vector2f(std::cos(a0), std::sin(a0)), color, 0.0f);
      PushVertex(out, centre + r * Eigen::Vector2f(std::cos(a1), std::sin(a1)), color, 0.0f);
    }
  }

  // A filled triangle, all three edges anti-aliased: it is grown about its incentre by half a
  // pixel, and vertex k carries its height over the opposite edge in e_k.
  static void PushTriangle(std::vector<OverlayVertex>* out, const Eigen::Vector2f& a,
                           const Eigen::Vector2f& b, const Eigen::Vector2f& c,
                           const Eigen::Vector4f& color) {
    const float la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    const Eigen::Vector2f ab = b - a, ac = c - a;
    const float area2 = std::abs(ab.x() * ac.y() - ab.y() * ac.x());
    const float perimeter = la + lb + lc;
    if (!(area2 > 1e-6f) || !(perimeter > 0.0f)) return;
    const Eigen::Vector2f incentre = (la * a + lb * b + lc * c) / perimeter;
    const float inradius = area2 / perimeter;
    const float k = (inradius + 0.5f) / inradius;
    const Eigen::Vector2f A = incentre + k * (a - incentre);
    const Eigen::Vector2f B = incentre + k * (b - incentre);
    const Eigen::Vector2f C = incentre + k * (c - incentre);
    PushVertex(out, A, color, k * area2 / la, 0.0f, 0.0f);
    PushVertex(out, B, color, 0.0f, k * area2 / lb, 0.0f);
    PushVertex(out, C, color, 0.0f, 0.0f, k * area2 / lc);
  }

  static void PushUpTriangle(std::vector<OverlayVertex>* out, const Eigen::Vector2f& centre,
                             float side, const Eigen::Vector4f& color) {
    const float h = side * 0.8660254f;
    PushTriangle(out, centre + Eigen::Vector2f(0.0f, -2.0f * h / 3.0f),
                 centre + Eigen::Vector2f(-0.5f * side, h / 3.0f),
                 centre + Eigen::Vector2f(0.5f * side, h / 3.0f), color);
  }

  // An arrow from a to b: shaft and head, with a white halo under both.
  static void PushArrow(std::vector<OverlayVertex>* out, const Eigen::Vector2f& a,
                        const Eigen::Vector2f& b, const Eigen::Vector4f& color, float scale) {
    Eigen::Vector2f d = b - a;
    const float length = d.norm();
    if (!(length > 1.0f)) return;
    d /= length;
    const Eigen::Vector2f n(-d.y(), d.x());
    const float head = std::min(9.0f * scale, 0.45f * length);
    const Eigen::Vector2f base = b - head * d;
    const Eigen::Vector4f halo(1.0f, 1.0f, 1.0f, 0.85f);
    PushSegment(out, a, base, halo, halo, 2.6f * scale, true);
    PushTriangle(out, b + 2.0f * scale * d,
                 base - 1.5f * scale * d + (0.45f * head + 2.0f * scale) * n,
                 base - 1.5f * scale * d - (0.45f * head + 2.0f * scale) * n, halo);
    PushSegment(out, a, base, color, color, 1.1f * scale, false);
    PushTriangle(out, b, base + 0.45f * head * n, base - 0.45f * head * n, color);
  }

  static Eigen::Vector4f Rgba(const Eigen::Vector3f& c) {
    return Eigen::Vector4f(c.x(), c.y(), c.z(), 1.0f);
  }

  // The polyline of overlay.path into path_vertices: a band per segment, a disc per point for
  // round joins. When the path extends the one drawn last (same camera and width), only the
  // new points are added.
  void BuildPath(const Overlay& overlay, const Eigen::Matrix4f& view_proj, const Camera& camera,
                 float half_width) {
    const size_t n = std::min(overlay.path.size(), overlay.path_colors.size());
    PathCache& k = path_cache;
    size_t from = 0;
    const size_t m = k.points.size();
    const bool extends = cache_path && k.half_width == half_width && k.view_proj == view_proj &&
                         m <= n &&
                         std::equal(k.points.begin(), k.points.end(), overlay.path.begin()) &&
                         std::equal(k.colors.begin(), k.colors.end(), overlay.path_colors.begin());
    if (extends) {
      from = m;
    } else {
      path_vertices.clear();
      path_uploaded = 0;
      k.points.clear();
      k.colors.clear();
      k.have_prev = false;
      k.view_proj = view_proj;
      k.half_width = half_width;
    }
    for (size_t i = from; i < n; ++i) {
      Eigen::Vector2f p;
      k.points.push_back(overlay.path[i]);
      k.colors.push_back(overlay.path_colors[i]);
      if (!camera.Project(overlay.path[i], fb_width, fb_height, &p) || !p.allFinite()) {
        k.have_prev = false;
        continue;
      }
      const Eigen::Vector4f c = Rgba(overlay.path_colors[i]);
      if (k.have_prev) {
        PushSegment(&path_vertices, k.prev, p, Rgba(overlay.path_colors[i - 1]), c, half_width,
                    false);
      }
      PushDisc(&path_vertices, p, half_width, c);
      k.prev = p;
      k.have_prev = true;
    }
  }

  // Outlines, axes and the scale bar of a map legend into `under`.
  void BuildLegend(const MapLegend& legend, const Camera& camera, float scale) {
    const Eigen::Vector4f ink(0.12f, 0.13f, 0.16f, 0.9f);
    for (const MapLegend::Segment& s : legend.outlines) {
      Eigen::Vector2f a, b;
      if (!camera.Project(s.a, fb_width, fb_height, &a) ||
          !camera.Project(s.b, fb_width, fb_height, &b)) {
        continue;
      }
      PushSegment(&under, a, b, ink, ink, 1.0f * scale, true);
    }
    Eigen::Vector2f o, x, y;
    if (AxisPixels(legend, camera, fb_width, fb_height, scale, &o, &x, &y)) {
      const Eigen::Vector4f axis(0.08f, 0.08f, 0.1f, 1.0f);
      PushArrow(&under, o, x, axis, scale);
      PushArrow(&under, o, y, axis, scale);
    }
    if (legend.scale_bar && camera.orthographic) {
      const ScaleBar bar = MakeScaleBar(camera, fb_width, fb_height, scale);
      if (bar.valid) {
        const Eigen::Vector4f paper(1.0f, 1.0f, 1.0f, 0.8f);
        const Eigen::Vector2f pad(8.0f * scale, 0.0f);
        // A white card behind bar and text, then the bar with end ticks.
        const float top = bar.left.y() - 17.0f * scale, bottom = bar.left.y() + 6.0f * scale;
        const float mid = 0.5f * (top + bottom);
        PushSegment(&under, Eigen::Vector2f(bar.left.x() - pad.x(), mid),
                    Eigen::Vector2f(bar.right.x() + pad.x(), mid), paper, paper,
                    0.5f * (bottom - top), false);
        PushSegment(&under, bar.left, bar.right, axis_ink(), axis_ink(), 1.5f * scale, false);
        for (const Eigen::Vector2f& end : {bar.left, bar.right}) {
          PushSegment(&under, end - Eigen::Vector2f(0.0f, 4.0f * scale),
                      end + Eigen::Vector2f(0.0f, 2.0f * scale), axis_ink(), axis_ink(),
                      1.0f * scale, false);
        }
      }
    }
  }
  static Eigen::Vector4f axis_ink() { return Eigen::Vector4f(0.08f, 0.08f, 0.1f, 1.0f); }

  // Subgoal triangles and the head dot into `over`.
  void BuildMarkers(const Overlay& overlay, const Camera& camera, float scale, float half_width) {
    const float side = overlay.marker_size * scale;
    const Eigen::Vector4f dark(0.1f, 0.1f, 0.1f, 1.0f);
    for (const Overlay::Marker& m : overlay.subgoals) {
      Eigen::Vector2f p;
      if (!camera.Project(m.position, fb_width, fb_height, &p) || !p.allFinite()) continue;
      PushUpTriangle(&over, p, side + 4.0f * scale, dark);
      PushUpTriangle(&over, p, side, Rgba(m.color));
    }
    const size_t n = std::min(overlay.path.size(), overlay.path_colors.size());
    if (overlay.draw_head && n > 0) {
      Eigen::Vector2f p;
      if (camera.Project(overlay.path[n - 1], fb_width, fb_height, &p) && p.allFinite()) {
        PushDisc(&over, p, 2.2f * half_width + 2.0f * scale, dark);
        PushDisc(&over, p, 1.6f * half_width + 1.0f * scale, Rgba(overlay.path_colors[n - 1]));
      }
    }
  }

  void BuildOverlay(const Overlay& overlay, const Camera& camera, float scale) {
    under.clear();
    over.clear();
    const float half_width = 0.5f * overlay.line_width * scale;
    if (overlay.legend) BuildLegend(*overlay.legend, camera, scale);
    BuildPath(overlay, camera.projection * camera.view, camera, half_width);
    BuildMarkers(overlay, camera, scale, half_width);
  }

  void DrawVertices(GLuint vao, GLint first, size_t count) {
    if (count == 0) return;
    gl.BindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, first, static_cast<GLsizei>(count));
  }

  void DrawOverlay() {
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl.UseProgram(overlay_program);
    gl.Uniform2f(u_size, static_cast<float>(fb_width), static_cast<float>(fb_height));
    // Legend and markers: one upload per frame.
    if (!under.empty() || !over.empty()) {
      under.insert(under.end(), over.begin(), over.end());
      gl.BindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
      gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(under.size() * sizeof(OverlayVertex)),
                    under.data(), GL_STREAM_DRAW);
    }
    // The path: only the vertices added since the last frame, unless the buffer must grow.
    if (path_vertices.size() > path_uploaded) {
      gl.BindBuffer(GL_ARRAY_BUFFER, path_vbo);
      if (path_vertices.size() > path_capacity) {
        path_capacity = std::max<size_t>(2 * path_vertices.size(), 4096);
        gl.BufferData(GL_ARRAY_BUFFER,
                      static_cast<GLsizeiptr>(path_capacity * sizeof(OverlayVertex)), nullptr,
                      GL_DYNAMIC_DRAW);
        path_uploaded = 0;
      }
      gl.BufferSubData(
          GL_ARRAY_BUFFER, static_cast<GLintptr>(path_uploaded * sizeof(OverlayVertex)),
          static_cast<GLsizeiptr>((path_vertices.size() - path_uploaded) * sizeof(OverlayVertex)),
          path_vertices.data() + path_uploaded);
      path_uploaded = path_vertices.size();
    }
    const size_t n_under = under.size() - over.size();
    DrawVertices(overlay_vao, 0, n_under);
    DrawVertices(path_vao, 0, path_vertices.size());
    DrawVertices(overlay_vao, static_cast<GLint>(n_under), over.size());
    gl.BindVertexArray(0);
  }

  // ---- One frame, phase by phase (SceneRenderer::Render) ----------------------------------
  // The viewport, clear colour and depth state, and the lit program with this camera.
  void BeginFrame(const RenderOptions& options, const Eigen::Matrix4f& frame_view_proj) {
    glViewport(0, 0, fb_width, fb_height);
    const Eigen::Vector3f& bg = options.background;
    glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);

    gl.UseProgram(mesh_program);
    gl.UniformMatrix4fv(u_view_proj, 1, GL_FALSE, frame_view_proj.data());
    const Eigen::Vector3f light = LightDirection();
    gl.Uniform3fv(u_light_dir, 1, light.data());
    gl.Uniform1f(u_ambient, kAmbient);
    gl.Uniform1i(u_grid, 0);
    view_proj = frame_view_proj;
    px_per_ndc = 0.5f * static_cast<float>(fb_height);
  }

  // The goal marker: a sphere at the scene's goal.
  void DrawGoal(const Scene& scene, const RenderOptions& options, float extent) {
    if (!options.draw_goal || !scene.has_goal) return;
    const float radius =
        options.goal_radius > 0 ? options.goal_radius : std::max(0.02f * extent, 0.03f);
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.translation() = scene.goal;
    Draw(sphere, Scaled(pose, Eigen::Vector3f::Constant(radius)), options.goal_color);
  }

  // The floor with its grid: the ground plane, or (floor_within_bounds) only the bounds' x-y
  // extent of it.
  void DrawFloor(const Scene& scene, const RenderOptions& options,
                 const Eigen::AlignedBox3f& bounds, float extent, float scale) {
    if (!options.draw_floor) return;
    const float spacing = options.grid_spacing > 0 ? options.grid_spacing : NiceSpacing(extent);
    gl.Uniform1i(u_grid, 1);
    gl.Uniform1f(u_grid_spacing, spacing);
    gl.Uniform2f(u_grid_origin, options.grid_origin.x(), options.grid_origin.y());
    gl.Uniform3fv(u_grid_color, 1, options.grid_color.data());
    gl.Uniform1f(u_grid_width, 1.0f * scale);
    Eigen::Vector3f half(3.0f * extent + 20.0f, 3.0f * extent + 20.0f, 1.0f);
    if (options.floor_within_bounds) {
      half.head<2>() = 0.5f * bounds.sizes().head<2>().cwiseMax(1e-4f);
    }
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.translation() =
        Eigen::Vector3f(bounds.center().x(), bounds.center().y(), scene.floor_height);
    const Eigen::Vector4f floor(options.floor_color.x(), options.floor_color.y(),
                                options.floor_color.z(), 1.0f);
    // Pushed back a little so that faces lying on the floor win the depth test.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    Draw(quad, Scaled(pose, half), floor);
    glDisable(GL_POLYGON_OFFSET_FILL);
    gl.Uniform1i(u_grid, 0);
  }

  // The opaque visuals, the goal marker and the floor, into the frame's framebuffer. The floor
  // comes after the opaque visuals, so that the depth test rejects its (grid-shaded) fragments
  // under walls and platforms before they are shaded. What stayed the same since the previous
  // frame comes from the static layer (drawn now if it is new); the rest is drawn over it.
  // Without a layer: everything, in the same order.
  void DrawOpaque(const Scene& scene, const RenderOptions& options,
                  const Eigen::AlignedBox3f& bounds, float extent, float scale) {
    const GLuint draw_fbo = samples > 1 ? msaa_fbo : resolve_fbo;
    LayerKey key;
    key.view_proj = view_proj;
    key.floor_height = scene.floor_height;
    key.bounds_min = bounds.min();
    key.bounds_max = bounds.max();
    key.has_goal = scene.has_goal;
    key.goal = scene.goal;
    bool layer = cache_static && LayerMatches(scene, key);
    if (!layer && cache_static && ChooseLayer(scene, key)) {
      MakeLayerFramebuffer();
      gl.BindFramebuffer(GL_FRAMEBUFFER, layer_fbo);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      for (size_t i = 0; i < scene.visuals.size(); ++i) {
        if (in_layer[i]) DrawVisual(scene.visuals[i]);
      }
      DrawGoal(scene, options, extent);
      DrawFloor(scene, options, bounds, extent, scale);
      layer = true;
    }
    gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    if (layer) {
      // A plain copy of both buffers (OpenGL 4.3; llvmpipe copies memory, where a blit would
      // draw two full-screen passes).
      const GLuint color = samples > 1 ? msaa_color : resolve_color;
      const GLuint depth = samples > 1 ? msaa_depth : resolve_depth;
      gl.CopyImageSubData(layer_color, GL_RENDERBUFFER, 0, 0, 0, 0, color, GL_RENDERBUFFER, 0, 0, 0,
                          0, fb_width, fb_height, 1);
      gl.CopyImageSubData(layer_depth, GL_RENDERBUFFER, 0, 0, 0, 0, depth, GL_RENDERBUFFER, 0, 0, 0,
                          0, fb_width, fb_height, 1);
      gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
      for (size_t i = 0; i < scene.visuals.size(); ++i) {
        const SceneVisual& v = scene.visuals[i];
        if (!in_layer[i] && v.rgba.w() >= 1.0f) DrawVisual(v);
      }
    } else {
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      for (const SceneVisual& v : scene.visuals) {
        if (v.rgba.w() >= 1.0f) DrawVisual(v);
      }
      DrawGoal(scene, options, extent);
      DrawFloor(scene, options, bounds, extent, scale);
    }
    if (cache_static) {
      previous = scene.visuals;
      previous_key = key;
      previous_valid = true;
    }
  }

  // Translucent visuals last (blended, no depth writes); blending stays on for the overlay.
  void DrawTranslucent(const Scene& scene) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const SceneVisual& v : scene.visuals) {
      if (v.rgba.w() < 1.0f) DrawVisual(v);
    }
    glDepthMask(GL_TRUE);
  }

  // Resolves the samples and reads the frame back into *target (resized to the framebuffer;
  // OpenGL's rows come bottom-up).
  void ReadBack(Image* target) {
    if (samples > 1) {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
      gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
      gl.BlitFramebuffer(0, 0, fb_width, fb_height, 0, 0, fb_width, fb_height, GL_COLOR_BUFFER_BIT,
                         GL_NEAREST);
    }
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, fb_width, fb_height, GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
    if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
      throw Error("render: OpenGL error " + std::to_string(err) + " while drawing");
    }
    if (target->width != fb_width || target->height != fb_height) {
      *target = Image(fb_width, fb_height);
    }
    for (int y = 0; y < fb_height; ++y) {
      const uint8_t* src = readback.data() + static_cast<size_t>(fb_height - 1 - y) * fb_width * 4;
      uint8_t* dst = target->rgb.data() + static_cast<size_t>(y) * fb_width * 3;
      for (int x = 0; x < fb_width; ++x) {
        dst[3 * x] = src[4 * x];
        dst[3 * x + 1] = src[4 * x + 1];
        dst[3 * x + 2] = src[4 * x + 2];
      }
    }
  }
};

SceneRenderer::SceneRenderer(const RenderOptions& options) : options_(options) {
  auto check = [](bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw Error(Location{"", 0, 0, field}, what);
  };
  auto in = [](int max) { return "must be in 1.." + std::to_string(max); };
  check(options.width >= 1 && options.width <= kMaxImageSide, "width", in(kMaxImageSide));
  check(options.height >= 1 && options.height <= kMaxImageSide, "height", in(kMaxImageSide));
  check(options.msaa_samples >= 1 && options.msaa_samples <= kMaxMsaaSamples, "msaa_samples",
        in(kMaxMsaaSamples));
  check(options.supersample >= 1 && options.supersample <= kMaxSupersample, "supersample",
        in(kMaxSupersample));
  check(options.grid_spacing >= 0.0f, "grid_spacing", "must be >= 0");
  check(options.goal_radius >= 0.0f, "goal_radius", "must be >= 0");

  impl_ = std::make_unique<Impl>();
  Impl& r = *impl_;
  const GlApi& gl = r.gl;
  r.mesh_program = r.Link(kMeshVertex, kMeshFragment);
  auto loc = [&](const char* name) { return gl.GetUniformLocation(r.mesh_program, name); };
  r.u_model = loc("u_model");
  r.u_view_proj = loc("u_view_proj");
  r.u_normal_matrix = loc("u_normal_matrix");
  r.u_color = loc("u_color");
  r.u_light_dir = loc("u_light_dir");
  r.u_ambient = loc("u_ambient");
  r.u_grid = loc("u_grid");
  r.u_grid_spacing = loc("u_grid_spacing");
  r.u_grid_origin = loc("u_grid_origin");
  r.u_grid_color = loc("u_grid_color");
  r.u_grid_width = loc("u_grid_width");
  r.overlay_program = r.Link(kOverlayVertex, kOverlayFragment);
  r.u_size = gl.GetUniformLocation(r.overlay_program, "u_size");

  using V = std::vector<Vertex>;
  using I = std::vector<uint32_t>;
  r.box = r.Build(MakeBox);
  r.sphere = r.Build([](V* v, I* i) { MakeSphere(v, i, 16, 32); });
  r.cylinder = r.Build([](V* v, I* i) { MakeCylinder(v, i, 32); });
  r.small_sphere = r.Build([](V* v, I* i) { MakeSphere(v, i, 6, 12); });
  r.small_cylinder = r.Build([](V* v, I* i) { MakeCylinder(v, i, 12); });
  r.quad = r.Build(MakeQuad);

  for (auto [vao, vbo] : {std::pair{&r.overlay_vao, &r.overlay_vbo}, {&r.path_vao, &r.path_vbo}}) {
    gl.GenVertexArrays(1, vao);
    gl.BindVertexArray(*vao);
    gl.GenBuffers(1, vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, *vbo);
    const GLsizei stride = sizeof(Impl::OverlayVertex);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride,
                           reinterpret_cast<void*>(2 * sizeof(float)));
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                           reinterpret_cast<void*>(6 * sizeof(float)));
    gl.EnableVertexAttribArray(2);
  }
  gl.BindVertexArray(0);

  r.cache_path = options.cache_path;
  r.cache_static = options.cache_static;
  r.MakeFramebuffers(options);
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    throw Error("render: OpenGL error " + std::to_string(err) + " while setting up");
  }
}

SceneRenderer::~SceneRenderer() {
  if (!impl_) return;
  Impl& r = *impl_;
  const GlApi& gl = r.gl;
  r.context.MakeCurrent();
  for (auto& [key, cached] : r.meshes) r.Release(&cached.geometry);
  r.Release(&r.box);
  r.Release(&r.sphere);
  r.Release(&r.cylinder);
  r.Release(&r.small_sphere);
  r.Release(&r.small_cylinder);
  r.Release(&r.quad);
  gl.DeleteVertexArrays(1, &r.overlay_vao);
  gl.DeleteBuffers(1, &r.overlay_vbo);
  gl.DeleteVertexArrays(1, &r.path_vao);
  gl.DeleteBuffers(1, &r.path_vbo);
  gl.DeleteProgram(r.mesh_program);
  gl.DeleteProgram(r.overlay_program);
  for (GLuint* fbo : {&r.msaa_fbo, &r.resolve_fbo, &r.layer_fbo}) {
    if (*fbo) gl.DeleteFramebuffers(1, fbo);
  }
  for (GLuint* rb : {&r.msaa_color, &r.msaa_depth, &r.resolve_color, &r.resolve_depth,
                     &r.layer_color, &r.layer_depth}) {
    if (*rb) gl.DeleteRenderbuffers(1, rb);
  }
}

const std::string& SceneRenderer::gl_renderer() const { return impl_->context.renderer(); }
const std::string& SceneRenderer::gl_version() const { return impl_->context.version(); }

Image SceneRenderer::Render(const Scene& scene, const Camera& camera, const Overlay* overlay) {
  Image image;
  Render(scene, camera, overlay, &image);
  return image;
}

void SceneRenderer::Render(const Scene& scene, const Camera& camera, const Overlay* overlay,
                           Image* out) {
  Impl& r = *impl_;
  r.context.MakeCurrent();
  const float scale = static_cast<float>(options_.supersample);

  // ---- Target and state, and the lit program with this camera.
  r.BeginFrame(options_, camera.projection * camera.view);

  // ---- Lit geometry: opaque visuals, goal and floor, then the translucent visuals.
  Eigen::AlignedBox3f bounds = scene.bounds;
  if (bounds.isEmpty())
    bounds = Eigen::AlignedBox3f(Eigen::Vector3f(-1, -1, 0), Eigen::Vector3f(1, 1, 1));
  const float extent = std::max(bounds.sizes().head<2>().maxCoeff(), 1e-3f);
  r.DrawOpaque(scene, options_, bounds, extent, scale);
  r.DrawTranslucent(scene);

  // ---- 2-D overlay on top.
  if (overlay != nullptr) {
    r.BuildOverlay(*overlay, camera, scale);
    r.DrawOverlay();
  }
  glDisable(GL_BLEND);

  // ---- Resolve the samples and read back, then average the supersampled frame down.
  r.ReadBack(options_.supersample > 1 ? &r.big : out);
  if (options_.supersample > 1) {
    if (out->width != options_.width || out->height != options_.height) {
      *out = Image(options_.width, options_.height);
    }
    const cv::Mat big(r.fb_height, r.fb_width, CV_8UC3, r.big.rgb.data());
    cv::Mat small(options_.height, options_.width, CV_8UC3, out->rgb.data());
    cv::resize(big, small, small.size(), 0, 0, cv::INTER_AREA);
  }

  // ---- Text: the legend's labels and the caption.
  if (overlay != nullptr && overlay->legend) DrawLegendText(*overlay->legend, camera, out);
  if (overlay != nullptr && !overlay->caption.empty()) {
    // Grid labels run along the top edge: the caption moves to the bottom left.
    const bool bottom = overlay->legend && !overlay->legend->column_labels.empty();
    DrawCaption(overlay->caption, out, bottom);
  }
}

namespace {

int TextWidth(const std::string& text, double font_scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline).width;
}

int WidestLine(const std::vector<std::string>& lines, double font_scale, int thickness) {
  int width = 0;
  for (const std::string& line : lines) {
    width = std::max(width, TextWidth(line, font_scale, thickness));
  }
  return width;
}

// Splits `text` at `separator` into pieces; the separators are dropped.
std::vector<std::string> SplitAt(const std::string& text, const std::string& separator) {
  std::vector<std::string> pieces;
  size_t begin = 0;
  for (size_t at = text.find(separator); at != std::string::npos;
       at = text.find(separator, begin)) {
    pieces.push_back(text.substr(begin, at - begin));
    begin = at + separator.size();
  }
  pieces.push_back(text.substr(begin));
  return pieces;
}

// Greedy line breaking: as many pieces per line as fit in `available` px, joined by
// `separator`. A piece wider than `available` on its own gets a line of its own.
std::vector<std::string> Fill(const std::vector<std::string>& pieces, const std::string& separator,
                              int available, double font_scale, int thickness) {
  std::vector<std::string> lines;
  for (const std::string& piece : pieces) {
    if (!lines.empty()) {
      const std::string longer = lines.back() + separator + piece;
      if (TextWidth(longer, font_scale, thickness) <= available) {
        lines.back() = longer;
        continue;
      }
    }
    lines.push_back(piece);
  }
  return lines;
}

// A caption line too wide for `available` px, broken into lines that fit: between its fields
// (separated by two spaces, as TrajectoryCaption writes them) first, then between words.
std::vector<std::string> WrapLine(const std::string& line, int available, double font_scale,
                                  int thickness) {
  std::vector<std::string> out;
  for (const std::string& part :
       Fill(SplitAt(line, "  "), "  ", available, font_scale, thickness)) {
    if (TextWidth(part, font_scale, thickness) <= available) {
      out.push_back(part);
      continue;
    }
    for (const std::string& words :
         Fill(SplitAt(part, " "), " ", available, font_scale, thickness)) {
      out.push_back(words);
    }
  }
  return out;
}

}  // namespace

void DrawCaption(const std::vector<std::string>& caption, Image* image, bool bottom) {
  if (caption.empty() || image->empty()) return;
  cv::Mat mat(image->height, image->width, CV_8UC3, image->rgb.data());
  const double natural_scale = std::clamp(image->height / 900.0, 0.35, 1.2);
  double font_scale = natural_scale;
  auto thickness_of = [](double scale) { return scale > 0.8 ? 2 : 1; };
  int thickness = thickness_of(font_scale);
  // The text must fit in the picture's width with its 6 px margins: a caption wider than that
  // is drawn smaller, down to 0.75 of its size (and never below 0.3), then broken into lines.
  const int available = std::max(image->width - 12, 1);
  std::vector<std::string> lines = caption;
  const int natural_width = WidestLine(lines, font_scale, thickness);
  if (natural_width > available) {
    const double smallest = std::max(0.3, 0.75 * natural_scale);
    font_scale = std::max(smallest, natural_scale * available / natural_width);
    thickness = thickness_of(font_scale);
    while (WidestLine(lines, font_scale, thickness) > available && font_scale > smallest) {
      font_scale = std::max(smallest, font_scale * 0.97);
      thickness = thickness_of(font_scale);
    }
    if (WidestLine(lines, font_scale, thickness) > available) {
      std::vector<std::string> wrapped;
      for (const std::string& line : caption) {
        for (std::string& part : WrapLine(line, available, font_scale, thickness)) {
          wrapped.push_back(std::move(part));
        }
      }
      lines = std::move(wrapped);
    }
  }
  int baseline = 0;
  const cv::Size probe =
      cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
  const int line_height = probe.height + baseline + 4;
  const int width = WidestLine(lines, font_scale, thickness);
  // A translucent dark band behind the text.
  const int band_height = std::min(line_height * static_cast<int>(lines.size()) + 6, image->height);
  const int top = bottom ? image->height - band_height : 0;
  const cv::Rect band(0, top, std::min(width + 12, image->width), band_height);
  cv::Mat roi = mat(band);
  roi.convertTo(roi, -1, 0.35, 0.0);
  for (size_t i = 0; i < lines.size(); ++i) {
    const cv::Point origin(6, top + 3 + line_height * static_cast<int>(i + 1) - baseline - 2);
    cv::putText(mat, lines[i], origin, cv::FONT_HERSHEY_SIMPLEX, font_scale,
                cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
  }
}

}  // namespace brhpo::render
