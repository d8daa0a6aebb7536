// The inspector viewport's frame rate: a 360° orbit in 120 frames around the ICT face subdivided
// once (37k vertices) with all 53 of its expressions, first on one pose, then with the ARKit
// capture playing (the positions re-evaluated from the rig every frame). Each frame is painted
// synchronously and finished (glFinish), so the figure is what the GL implementation sustains.
// Run it under Xvfb (software GL on a machine without a GPU):
//   xvfb-run -a -s "-screen 0 1280x1024x24" build/bench/bench_viewport [--frames 120]
// FACEGRAPH_VIEWPORT_SAMPLES=4 forces the multisampling a GPU gets (ui/views/viewport_widget.cpp).
// Skips with a message when ../shared/data is absent.
#include <QApplication>
#include <QElapsedTimer>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "core/subdivision.hpp"
#include "tests/support/ict_case.hpp"
#include "ui/views/viewport_widget.hpp"

namespace {

// Frames per second of `frames` synchronous paints, each turning the camera by 360°/frames and
// calling `each` first.
template <class Each>
double orbit_fps(fg::ui::ViewportWidget& view, int frames, const Each& each) {
  QElapsedTimer timer;
  timer.start();
  for (int i = 0; i < frames; ++i) {
    each(i);
    view.camera(0).orbit(2 * M_PI / frames, 0);
    view.repaint();
    view.makeCurrent();
    view.context()->functions()->glFinish();
    view.doneCurrent();
    QApplication::processEvents();
  }
  return frames / (static_cast<double>(timer.nsecsElapsed()) * 1e-9);
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  int frames = 120;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--frames")) frames = std::max(1, std::atoi(argv[i + 1]));
  if (!fg::testing::ict_data_available()) {
    std::printf("viewport bench: ICT data not found under %s, skipped\n", FACEGRAPH_DATA_DIR);
    return 0;
  }
  const fg::testing::IctCase ict = fg::testing::make_ict_case();
  auto rig = std::make_shared<fg::Rig>(fg::subdivide_rig(ict.oracle_target, {}));
  // The capture's weights in the rig's shape order.
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(ict.weights.rows(), rig->num_shapes());
  for (size_t j = 0; j < ict.expressions.size(); ++j)
    if (const int k = rig->find_shape(ict.expressions[j]); k >= 0)
      W.col(k) = ict.weights.col(static_cast<Eigen::Index>(j));

  fg::ui::ViewportWidget view;
  view.resize(1280, 800);
  view.show();
  fg::ui::ViewPane pane;
  pane.label = "target";
  pane.topology = std::make_shared<fg::Mesh>(rig->neutral);
  pane.num_frames = static_cast<int>(W.rows());
  pane.positions = [rig, W](int f) { return rig->evaluate(W.row(f).transpose()); };
  view.set_panes({pane});
  for (int i = 0; i < 20; ++i) QApplication::processEvents();  // mapped, first paint done

  const char* gl = reinterpret_cast<const char*>([&] {
    view.makeCurrent();
    const GLubyte* renderer = view.context()->functions()->glGetString(GL_RENDERER);
    view.doneCurrent();
    return renderer;
  }());
  std::printf("viewport: %d vertices, %d faces, %d shapes, %dx%d, GL renderer: %s, %d× MSAA\n",
              rig->num_vertices(), rig->neutral.num_faces(), rig->num_shapes(), view.width(),
              view.height(), gl ? gl : "?", view.format().samples());
  const double still = orbit_fps(view, frames, [](int) {});
  const double playing =
      orbit_fps(view, frames, [&](int i) { view.set_frame(i % pane.num_frames); });
  std::printf("orbit of %d frames, one pose:        %.1f fps\n", frames, still);
  std::printf("orbit of %d frames, capture playing: %.1f fps\n", frames, playing);
  return 0;
}
