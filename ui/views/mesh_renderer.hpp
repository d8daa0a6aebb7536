// The GL 3.3 core drawing of one viewport pane: a shaded triangle soup (smooth or flat normals,
// region tint or an error heat map, wireframe from per-corner edge coordinates in the same pass)
// and marker points.
// Create, upload and draw with the owning QOpenGLWidget's context current.
#pragma once

#include <QColor>
#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <memory>
#include <vector>

#include "ui/views/render_geometry.hpp"

namespace fg::ui {

struct DrawOptions {
  bool wireframe = true;
  bool region_tint = true;
  bool flat_shading = false;
  bool markers = true;
};

struct MarkerPoint {
  std::array<float, 3> position;
  std::array<float, 3> color;
};

class MeshRenderer : protected QOpenGLExtraFunctions {
 public:
  MeshRenderer();
  ~MeshRenderer();  // call destroy() first, with the context current
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  // Compiles the shaders; throws std::runtime_error with the GL log if they do not build.
  void initialize();
  void destroy();

  void upload(const RenderGeometry& geometry);
  void upload_markers(const std::vector<MarkerPoint>& markers);
  // view, projection: 4×4 column-major (OpenGL) matrices.
  void draw(const float* view, const float* projection, const DrawOptions& options);

 private:
  QOpenGLShaderProgram surface_, points_;
  QOpenGLVertexArrayObject surface_vao_, points_vao_;
  QOpenGLBuffer surface_vbo_{QOpenGLBuffer::VertexBuffer}, points_vbo_{QOpenGLBuffer::VertexBuffer};
  int corner_count_ = 0, marker_count_ = 0;
};

// Tint of region r (cycled) for surfaces and markers.
QColor region_color(int r);

// The heat map's colour ramp (dark blue, blue, green, yellow, red) at t ∈ [0, 1]: the shader and
// the legend both use these stops.
inline constexpr int kHeatStops = 5;
QColor heat_stop(int i);
QColor heat_color(double t);

}  // namespace fg::ui
