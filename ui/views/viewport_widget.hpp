// The 3D view of the inspector: one pane, or several side by side (source | target), each an
// animated mesh (or point cloud) with regions and markers; all panes show the same frame and
// turn together. Orbit: left drag; pan: middle drag or Shift+left; zoom: wheel; F: frame.
#pragma once

#include <QOpenGLWidget>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "core/subdivision.hpp"
#include "ui/views/camera.hpp"
#include "ui/views/mesh_renderer.hpp"

class QLabel;

namespace fg::ui {

// What one pane shows. The callbacks keep whatever they read alive (capture the ValuePtr).
struct ViewPane {
  std::string label;                     // drawn in the pane's corner, e.g. "source"
  std::shared_ptr<const Mesh> topology;  // faces; null: the positions are drawn as points
  int num_frames = 1;
  // Positions of frame f ∈ [0, num_frames): #V×3 (V = the topology's vertex count).
  std::function<Positions(int)> positions;
  std::vector<std::string> frame_labels;  // empty or #num_frames, e.g. shape names of a rig
  std::vector<int> vertex_region;         // empty or #V region indices (−1: none)
  std::vector<int> marker_vertices;       // vertices drawn as marker points
  std::vector<int> marker_region;         // empty or one region per marker (its colour)
  // Heat map of frame f: #V values in [0, 1] painted over the shading (an empty vector or no
  // callback: none). Read again by refresh(), e.g. when the A/B choice behind it changes.
  std::function<Eigen::VectorXf(int)> heat;
};

class ViewportWidget : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit ViewportWidget(QWidget* parent = nullptr);
  ~ViewportWidget() override;

  // Replaces what is shown, shows frame 0 (clamped to each pane's frames) and frames the view.
  void set_panes(std::vector<ViewPane> panes);
  void clear();
  int num_panes() const { return static_cast<int>(panes_.size()); }
  const ViewPane& pane(int p) const { return panes_[p].pane; }

  void set_frame(int frame);
  int frame() const { return frame_; }
  // Reads every pane's positions and heat map at the current frame again.
  void refresh() { update_geometry(); }
  // Pane p's heat values at the current frame (#V of the cage; empty: none).
  const Eigen::VectorXf& drawn_heat(int p) const { return panes_[p].heat; }

  void set_options(const DrawOptions& options);
  const DrawOptions& options() const { return options_; }
  // Draws the OpenSubdiv refinement (levels 1…3) instead of the cage; 0 turns it off.
  void set_smooth_levels(int levels);
  int smooth_levels() const { return smooth_levels_; }

  // Frames every pane's camera on its content.
  void frame_all();
  OrbitCamera& camera(int p) { return panes_[p].camera; }

  QColor clear_color() const { return QColor(44, 46, 52); }
  // The pane's area and the projection of its current positions' bounding box, in logical
  // pixels of the widget.
  QRect pane_rect(int p) const;
  QRect projected_bounds(int p) const;
  // Pane p's positions at the current frame (the cage), and the surface drawn from them (its
  // OpenSubdiv refinement in smooth preview; no faces when the pane is a point cloud).
  const Positions& drawn_positions(int p) const { return panes_[p].drawn; }
  const Mesh& shown_surface(int p) const { return panes_[p].surface; }

 signals:
  void frame_shown(int frame);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int width, int height) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  struct PaneState {
    ViewPane pane;
    OrbitCamera camera;
    std::optional<SubdivisionOperator> refinement;  // for smooth preview, built on demand
    std::vector<int> refined_region;                // the refined vertices' regions
    Positions drawn;                                // positions at the current frame
    Eigen::VectorXf heat;                           // heat at the current frame (cage)
    Mesh surface;                                   // what is shaded: cage or refinement
    bool refined = false;                           // surface is the refinement
    std::unique_ptr<MeshRenderer> renderer;         // created with the GL context
    bool dirty = true;                              // geometry to (re)upload
  };

  void update_geometry();  // recomputes every pane's drawn positions at frame_
  void update_labels();    // the pane labels (child widgets over the GL image)
  void upload(PaneState& state);
  void release_gl();

  std::vector<PaneState> panes_;
  int frame_ = 0;
  int smooth_levels_ = 0;
  DrawOptions options_;
  bool gl_ready_ = false;
  bool user_moved_view_ = false;
  QPoint last_mouse_;
  std::vector<QLabel*> labels_;
  QString gl_error_;  // why nothing can be drawn (shaders rejected), shown instead
};

}  // namespace fg::ui
