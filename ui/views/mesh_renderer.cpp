#include "ui/views/mesh_renderer.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

namespace fg::ui {

namespace {

#ifndef GL_PROGRAM_POINT_SIZE
#define GL_PROGRAM_POINT_SIZE 0x8642
#endif

constexpr const char* surface_vertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 edge;
layout(location = 3) in float region;
layout(location = 4) in float heat;
uniform mat4 view;
uniform mat4 projection;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_edge;
out float v_heat;
flat out int v_region;
void main() {
  v_heat = heat;
  vec4 p = view * vec4(position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(view) * normal;
  v_edge = edge;
  v_region = int(region + 0.5) - (region < 0.0 ? 1 : 0);
  gl_Position = projection * p;
}
)";

constexpr const char* surface_fragment = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in vec3 v_edge;
in float v_heat;
flat in int v_region;
uniform bool flat_shading;
uniform bool wireframe;
uniform bool region_tint;
uniform vec3 palette[8];
uniform vec3 heat_ramp[5];
out vec4 color;
vec3 heat_color(float t) {
  float x = clamp(t, 0.0, 1.0) * 4.0;
  int i = min(int(x), 3);
  return mix(heat_ramp[i], heat_ramp[i + 1], x - float(i));
}
void main() {
  vec3 n = flat_shading ? cross(dFdx(v_position), dFdy(v_position)) : v_normal;
  n = normalize(n);
  vec3 to_eye = normalize(-v_position);
  if (dot(n, to_eye) < 0.0) n = -n;  // two-sided: open meshes show their inside lit too
  vec3 base = vec3(0.78, 0.74, 0.70);
  if (v_heat >= 0.0)
    base = heat_color(v_heat);  // the heat map replaces the region tint
  else if (region_tint && v_region >= 0)
    base = mix(base, palette[v_region % 8], 0.45);
  // Key light from the upper left of the eye, a dimmer fill, a soft rim and a little specular.
  vec3 key = normalize(vec3(-0.4, 0.6, 0.7));
  vec3 fill = normalize(vec3(0.6, -0.2, 0.5));
  float diffuse = max(dot(n, key), 0.0) * 0.75 + max(dot(n, fill), 0.0) * 0.25;
  float specular = pow(max(dot(reflect(-key, n), to_eye), 0.0), 32.0) * 0.25;
  vec3 shaded = base * (0.18 + diffuse) + vec3(specular);
  if (wireframe) {
    vec3 width = fwidth(v_edge);
    vec3 a = smoothstep(vec3(0.0), 1.5 * width, v_edge);
    float line = 1.0 - min(min(a.x, a.y), a.z);
    shaded = mix(shaded, vec3(0.08, 0.09, 0.11), 0.55 * line);
  }
  color = vec4(shaded, 1.0);
}
)";

constexpr const char* points_vertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 point_color;
uniform mat4 view;
uniform mat4 projection;
out vec3 v_color;
void main() {
  gl_Position = projection * view * vec4(position, 1.0);
  gl_Position.z -= 0.002 * gl_Position.w;  // markers sit on the surface: keep them in front
  gl_PointSize = 9.0;
  v_color = point_color;
}
)";

constexpr const char* points_fragment = R"(#version 330 core
in vec3 v_color;
out vec4 color;
void main() {
  vec2 d = gl_PointCoord - vec2(0.5);
  float r = length(d);
  if (r > 0.5) discard;
  color = vec4(r > 0.36 ? vec3(0.05) : v_color, 1.0);
}
)";

void build(QOpenGLShaderProgram& program, const char* vertex, const char* fragment,
           const char* what) {
  if (!program.addShaderFromSourceCode(QOpenGLShader::Vertex, vertex) ||
      !program.addShaderFromSourceCode(QOpenGLShader::Fragment, fragment) || !program.link())
    throw std::runtime_error(std::string("viewport: the ") + what +
                             " shader does not build: " + program.log().toStdString());
}

}  // namespace

QColor region_color(int r) {
  static const QColor palette[8] = {
      QColor(90, 150, 255), QColor(255, 140, 80), QColor(110, 210, 120), QColor(230, 100, 200),
      QColor(240, 220, 80), QColor(80, 220, 220), QColor(200, 120, 90),  QColor(160, 130, 255)};
  return palette[((r % 8) + 8) % 8];
}

QColor heat_stop(int i) {
  static const QColor stops[kHeatStops] = {QColor(25, 30, 110), QColor(40, 110, 230),
                                           QColor(60, 190, 90), QColor(245, 215, 50),
                                           QColor(220, 40, 30)};
  return stops[std::clamp(i, 0, kHeatStops - 1)];
}

QColor heat_color(double t) {
  const double x = std::clamp(t, 0.0, 1.0) * (kHeatStops - 1);
  const int i = std::min(static_cast<int>(x), kHeatStops - 2);
  const double u = x - i;
  const QColor a = heat_stop(i), b = heat_stop(i + 1);
  return QColor::fromRgbF(float(a.redF() + (b.redF() - a.redF()) * u),
                          float(a.greenF() + (b.greenF() - a.greenF()) * u),
                          float(a.blueF() + (b.blueF() - a.blueF()) * u));
}

MeshRenderer::MeshRenderer() = default;
MeshRenderer::~MeshRenderer() = default;

void MeshRenderer::initialize() {
  initializeOpenGLFunctions();
  build(surface_, surface_vertex, surface_fragment, "surface");
  build(points_, points_vertex, points_fragment, "marker");
  surface_vao_.create();
  surface_vbo_.create();
  surface_vao_.bind();
  surface_vbo_.bind();
  const int stride = sizeof(RenderVertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(RenderVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(RenderVertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(RenderVertex, edge)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(RenderVertex, region)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(RenderVertex, heat)));
  surface_vao_.release();

  points_vao_.create();
  points_vbo_.create();
  points_vao_.bind();
  points_vbo_.bind();
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MarkerPoint),
                        reinterpret_cast<void*>(offsetof(MarkerPoint, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MarkerPoint),
                        reinterpret_cast<void*>(offsetof(MarkerPoint, color)));
  points_vao_.release();
}

void MeshRenderer::destroy() {
  surface_vao_.destroy();
  surface_vbo_.destroy();
  points_vao_.destroy();
  points_vbo_.destroy();
  surface_.removeAllShaders();
  points_.removeAllShaders();
}

void MeshRenderer::upload(const RenderGeometry& geometry) {
  surface_vbo_.bind();
  surface_vbo_.allocate(geometry.corners.data(),
                        static_cast<int>(geometry.corners.size() * sizeof(RenderVertex)));
  corner_count_ = static_cast<int>(geometry.corners.size());
}

void MeshRenderer::upload_markers(const std::vector<MarkerPoint>& markers) {
  points_vbo_.bind();
  points_vbo_.allocate(markers.data(), static_cast<int>(markers.size() * sizeof(MarkerPoint)));
  marker_count_ = static_cast<int>(markers.size());
}

void MeshRenderer::draw(const float* view, const float* projection, const DrawOptions& options) {
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  if (corner_count_ > 0) {
    surface_.bind();
    glUniformMatrix4fv(surface_.uniformLocation("view"), 1, GL_FALSE, view);
    glUniformMatrix4fv(surface_.uniformLocation("projection"), 1, GL_FALSE, projection);
    surface_.setUniformValue("flat_shading", options.flat_shading);
    surface_.setUniformValue("wireframe", options.wireframe);
    surface_.setUniformValue("region_tint", options.region_tint);
    for (int r = 0; r < 8; ++r) {
      const QColor c = region_color(r);
      surface_.setUniformValue(QString("palette[%1]").arg(r).toUtf8().constData(),
                               QVector3D(c.redF(), c.greenF(), c.blueF()));
    }
    for (int i = 0; i < kHeatStops; ++i) {
      const QColor c = heat_stop(i);
      surface_.setUniformValue(QString("heat_ramp[%1]").arg(i).toUtf8().constData(),
                               QVector3D(c.redF(), c.greenF(), c.blueF()));
    }
    surface_vao_.bind();
    glDrawArrays(GL_TRIANGLES, 0, corner_count_);
    surface_vao_.release();
    surface_.release();
  }
  if (options.markers && marker_count_ > 0) {
    glEnable(GL_PROGRAM_POINT_SIZE);
    points_.bind();
    glUniformMatrix4fv(points_.uniformLocation("view"), 1, GL_FALSE, view);
    glUniformMatrix4fv(points_.uniformLocation("projection"), 1, GL_FALSE, projection);
    points_vao_.bind();
    glDrawArrays(GL_POINTS, 0, marker_count_);
    points_vao_.release();
    points_.release();
  }
}

}  // namespace fg::ui
