#include "ui/views/viewport_widget.hpp"

#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "core/error.hpp"
#include "ui/views/render_geometry.hpp"

namespace fg::ui {

namespace {

// Multisampling for the viewport: 4× on a GPU; none with a software rasteriser (Mesa's llvmpipe,
// softpipe, swrast: a render farm node, a VM, Xvfb), where 4× halves the frame rate of a 37k-vertex
// face (16.9 against 32.3 fps, bench/viewport_bench.cpp). FACEGRAPH_VIEWPORT_SAMPLES overrides it.
// The renderer is asked once, of a probe context; if none can be made, 4×.
int viewport_samples() {
  static const int samples = [] {
    if (const char* set = std::getenv("FACEGRAPH_VIEWPORT_SAMPLES"))
      return std::clamp(std::atoi(set), 0, 16);
    QOpenGLContext probe;
    QOffscreenSurface surface;
    surface.create();
    if (!probe.create() || !probe.makeCurrent(&surface)) return 4;
    const char* renderer =
        reinterpret_cast<const char*>(probe.functions()->glGetString(GL_RENDERER));
    const bool software =
        renderer && (std::strstr(renderer, "llvmpipe") || std::strstr(renderer, "softpipe") ||
                     std::strstr(renderer, "Software Rasterizer"));
    probe.doneCurrent();
    return software ? 0 : 4;
  }();
  return samples;
}

// The refined vertices take the region of the coarse vertex with the largest stencil weight
// (as subdivide_rig labels them).
std::vector<int> refined_regions(const SubdivisionOperator& op, const std::vector<int>& coarse) {
  if (coarse.empty()) return {};
  std::vector<int> fine(op.S.rows(), -1);
  for (int row = 0; row < op.S.outerSize(); ++row) {
    double best = -1;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(op.S, row); it; ++it)
      if (it.value() > best) {
        best = it.value();
        fine[row] = coarse[it.col()];
      }
  }
  return fine;
}

}  // namespace

ViewportWidget::ViewportWidget(QWidget* parent) : QOpenGLWidget(parent) {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setSamples(viewport_samples());
  setFormat(format);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(200, 140);
}

ViewportWidget::~ViewportWidget() {
  makeCurrent();
  release_gl();
  doneCurrent();
}

void ViewportWidget::release_gl() {
  for (auto& state : panes_)
    if (state.renderer) {
      state.renderer->destroy();
      state.renderer.reset();
    }
}

void ViewportWidget::set_panes(std::vector<ViewPane> panes) {
  if (gl_ready_) {
    makeCurrent();
    release_gl();
    doneCurrent();
  }
  panes_.clear();
  for (auto& pane : panes) {
    PaneState state;
    state.pane = std::move(pane);
    panes_.push_back(std::move(state));
  }
  frame_ = 0;
  update_geometry();
  update_labels();
  frame_all();
  user_moved_view_ = false;
}

void ViewportWidget::clear() {
  set_panes({});
}

void ViewportWidget::set_frame(int frame) {
  frame_ = std::max(frame, 0);
  update_geometry();
  update_labels();
  emit frame_shown(frame_);
}

void ViewportWidget::set_options(const DrawOptions& options) {
  options_ = options;
  update();
}

void ViewportWidget::set_smooth_levels(int levels) {
  smooth_levels_ = std::clamp(levels, 0, 3);
  for (auto& state : panes_) state.refinement.reset();
  update_geometry();
}

void ViewportWidget::update_geometry() {
  for (auto& state : panes_) {
    const ViewPane& pane = state.pane;
    const int f = std::clamp(frame_, 0, std::max(pane.num_frames - 1, 0));
    state.drawn = pane.positions ? pane.positions(f) : Positions();
    state.heat = pane.heat ? pane.heat(f) : Eigen::VectorXf();
    if (state.heat.size() != state.drawn.rows()) state.heat.resize(0);
    if (smooth_levels_ > 0 && pane.topology &&
        state.drawn.rows() == pane.topology->num_vertices()) {
      if (!state.refinement) {
        try {
          state.refinement =
              make_subdivision_operator(*pane.topology, SubdivisionOptions{smooth_levels_, {}});
          state.refined_region = refined_regions(*state.refinement, pane.vertex_region);
        } catch (const InputError&) {
          // A topology OpenSubdiv rejects (non-manifold) is shown as the cage.
        }
      }
    }
    const bool has_faces = pane.topology && state.drawn.rows() == pane.topology->num_vertices();
    if (has_faces && state.refinement) {
      state.surface = state.refinement->refine(state.drawn);
      state.refined = true;
    } else if (has_faces) {
      state.surface = with_positions(*pane.topology, state.drawn);
      state.refined = false;
    } else {
      state.surface = Mesh();
      state.refined = false;
    }
    state.dirty = true;
  }
  update();
}

void ViewportWidget::upload(PaneState& state) {
  const ViewPane& pane = state.pane;
  const bool has_faces = state.surface.num_faces() > 0;
  // The refinement carries the heat as it carries positions (the same stencils).
  const Eigen::VectorXf heat =
      state.refined && state.heat.size() > 0
          ? Eigen::VectorXf((state.refinement->S * state.heat.cast<double>()).cast<float>())
          : state.heat;
  state.renderer->upload(
      has_faces
          ? build_render_geometry(state.surface, state.surface.V,
                                  state.refined ? state.refined_region : pane.vertex_region, heat)
          : RenderGeometry{});

  // Markers at their vertices; without faces every position is a point.
  std::vector<MarkerPoint> points;
  auto add_point = [&](int v, QColor c) {
    if (v < 0 || v >= state.drawn.rows()) return;
    points.push_back(
        {{float(state.drawn(v, 0)), float(state.drawn(v, 1)), float(state.drawn(v, 2))},
         {float(c.redF()), float(c.greenF()), float(c.blueF())}});
  };
  if (!has_faces) {
    for (int v = 0; v < state.drawn.rows(); ++v)
      add_point(v, pane.vertex_region.empty() ? QColor(220, 220, 220)
                                              : region_color(pane.vertex_region[v]));
  }
  for (std::size_t m = 0; m < pane.marker_vertices.size(); ++m)
    add_point(pane.marker_vertices[m], pane.marker_region.empty()
                                           ? QColor(255, 230, 60)
                                           : region_color(pane.marker_region[m]));
  state.renderer->upload_markers(points);
  state.dirty = false;
}

void ViewportWidget::frame_all() {
  for (int p = 0; p < num_panes(); ++p) {
    auto& state = panes_[p];
    const auto [lo, hi] = bounds_of(state.drawn);
    const QRect rect = pane_rect(p);
    state.camera.frame(lo, hi, double(std::max(rect.width(), 1)) / std::max(rect.height(), 1));
  }
  update();
}

QRect ViewportWidget::pane_rect(int p) const {
  const int n = std::max(num_panes(), 1);
  const int x0 = width() * p / n, x1 = width() * (p + 1) / n;
  return QRect(x0, 0, x1 - x0, height());
}

QRect ViewportWidget::projected_bounds(int p) const {
  const auto& state = panes_[p];
  const auto [lo, hi] = bounds_of(state.drawn);
  const QRect rect = pane_rect(p);
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d c((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                            (corner & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d s = state.camera.project(c, rect.width(), rect.height());
    x0 = std::min(x0, s.x());
    x1 = std::max(x1, s.x());
    y0 = std::min(y0, s.y());
    y1 = std::max(y1, s.y());
  }
  return QRect(QPoint(int(std::floor(x0)) + rect.x(), int(std::floor(y0))),
               QPoint(int(std::ceil(x1)) + rect.x(), int(std::ceil(y1))))
      .intersected(rect);
}

void ViewportWidget::update_labels() {
  while (int(labels_.size()) < std::max(num_panes(), 1)) {
    auto* label = new QLabel(this);
    label->setStyleSheet("color: rgb(225, 225, 230); background: transparent;");
    label->setAttribute(Qt::WA_TransparentForMouseEvents);
    labels_.push_back(label);
  }
  for (int p = 0; p < int(labels_.size()); ++p) {
    QLabel* label = labels_[p];
    if ((panes_.empty() || !gl_error_.isEmpty()) && p == 0) {
      label->setText(gl_error_.isEmpty() ? tr("Nothing to show for this node") : gl_error_);
      label->setWordWrap(true);
      label->setAlignment(Qt::AlignCenter);
      label->setGeometry(rect());
      label->show();
      continue;
    }
    if (p >= num_panes()) {
      label->hide();
      continue;
    }
    const ViewPane& pane = panes_[p].pane;
    QString text = QString::fromStdString(pane.label);
    const int f = std::min(frame_, pane.num_frames - 1);
    if (pane.num_frames > 1) text += QString("  %1 / %2").arg(f + 1).arg(pane.num_frames);
    if (f >= 0 && f < int(pane.frame_labels.size()))
      text += "  " + QString::fromStdString(pane.frame_labels[f]);
    label->setText(text);
    label->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    label->setGeometry(pane_rect(p).adjusted(8, 6, -8, -6));
    label->show();
  }
}

void ViewportWidget::resizeGL(int, int) {
  update_labels();
  // Until the user turns the view, it keeps the content framed as the layout settles.
  if (!user_moved_view_) frame_all();
}

void ViewportWidget::initializeGL() {
  gl_ready_ = true;
  // The context is recreated when the widget moves to another window: resources are rebuilt.
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
    makeCurrent();
    release_gl();
    doneCurrent();
  });
}

void ViewportWidget::paintGL() {
  auto* gl = context()->functions();
  const QColor clear = clear_color();
  gl->glClearColor(clear.redF(), clear.greenF(), clear.blueF(), 1.0f);
  gl->glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const qreal ratio = devicePixelRatioF();
  for (int p = 0; p < num_panes(); ++p) {
    auto& state = panes_[p];
    if (!state.renderer) {
      if (!gl_error_.isEmpty()) break;
      try {
        auto renderer = std::make_unique<MeshRenderer>();
        renderer->initialize();
        state.renderer = std::move(renderer);
      } catch (const std::runtime_error& error) {
        // No GL 3.3 core here (or a driver that rejects the shaders): say so in the view.
        gl_error_ = QString::fromStdString(error.what());
        qWarning("%s", error.what());
        update_labels();
        break;
      }
      state.dirty = true;
    }
    if (state.dirty) upload(state);
    const QRect rect = pane_rect(p);
    gl->glViewport(int(rect.x() * ratio), 0, int(rect.width() * ratio), int(rect.height() * ratio));
    const Eigen::Matrix4f view = state.camera.view_matrix();
    const Eigen::Matrix4f projection = state.camera.projection_matrix(
        double(std::max(rect.width(), 1)) / std::max(rect.height(), 1));
    state.renderer->draw(view.data(), projection.data(), options_);
  }
  gl->glViewport(0, 0, int(width() * ratio), int(height() * ratio));

  // Pane separators: a scissored clear (no QPainter over GL: its glyph cache would outlive the
  // context at exit; the labels are child widgets).
  gl->glEnable(GL_SCISSOR_TEST);
  gl->glClearColor(0.6f, 0.6f, 0.62f, 1.0f);
  for (int p = 1; p < num_panes(); ++p) {
    gl->glScissor(int(pane_rect(p).x() * ratio), 0, std::max(1, int(ratio)), int(height() * ratio));
    gl->glClear(GL_COLOR_BUFFER_BIT);
  }
  gl->glDisable(GL_SCISSOR_TEST);
}

void ViewportWidget::mousePressEvent(QMouseEvent* event) {
  last_mouse_ = event->position().toPoint();
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* event) {
  const QPoint now = event->position().toPoint();
  const QPoint d = now - last_mouse_;
  last_mouse_ = now;
  user_moved_view_ = true;
  const double h = std::max(height(), 1);
  const bool pan =
      (event->buttons() & Qt::MiddleButton) ||
      ((event->buttons() & Qt::LeftButton) && (event->modifiers() & Qt::ShiftModifier));
  for (auto& state : panes_) {
    if (pan)
      state.camera.pan(-d.x() / h, d.y() / h);
    else if (event->buttons() & Qt::LeftButton)
      state.camera.orbit(-d.x() * 0.01, d.y() * 0.01);
  }
  update();
}

void ViewportWidget::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  for (auto& state : panes_) state.camera.zoom(std::pow(0.85, steps));
  user_moved_view_ = true;
  update();
}

void ViewportWidget::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_F)
    frame_all();
  else
    QOpenGLWidget::keyPressEvent(event);
}

}  // namespace fg::ui
