#include "core/retarget_stages.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>

#include "core/error.hpp"
#include "core/rigid_fit.hpp"

namespace fg {
namespace {

// Twelve markers on a curved patch (cm), the capture's columns in reverse order of the set's.
struct NeutralTake {
  MarkerSet markers;
  Positions truth;  // #M×3 in the first frame's head pose
  Animation capture;
};

NeutralTake neutral_take(int frames, double noise, unsigned seed) {
  NeutralTake t;
  const int M = 12;
  t.truth.resize(M, 3);
  for (int m = 0; m < M; ++m) {
    const double x = (m % 4) - 1.5, y = (m / 4) - 1.0;
    t.truth.row(m) << 2 * x, 2 * y, -0.3 * (x * x + y * y);
    t.markers.markers.push_back({"m" + std::to_string(m), -1, "c" + std::to_string(m), m, "all"});
  }
  t.capture.kind = Animation::Kind::MarkersOnly;
  t.capture.fps = 60;
  for (int m = M - 1; m >= 0; --m) t.capture.marker_names.push_back("c" + std::to_string(m));
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, noise);
  for (int f = 0; f < frames; ++f) {
    // The head sways a few degrees and millimetres during the take; frame 0 is the reference.
    const double a = f == 0 ? 0.0 : 0.05 * std::sin(0.3 * f),
                 b = f == 0 ? 0.0 : 0.2 * std::cos(0.2 * f);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    Positions frame(M, 3);
    for (int m = 0; m < M; ++m) {
      const Eigen::RowVector3d p =
          t.truth.row(m) * R.transpose() + Eigen::RowVector3d(b, 0.5 * b, 0);
      frame.row(M - 1 - m) = p + Eigen::RowVector3d(normal(rng), normal(rng), normal(rng));
    }
    t.capture.frames.push_back(frame);
    t.capture.frame_numbers.push_back(f + 1);
  }
  return t;
}

double rms(const Positions& a, const Positions& b) {
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

TEST(NeutralCapture, OneFrameIsTakenAsItIs) {
  const NeutralTake t = neutral_take(1, 0.05, 1);
  const Positions n = neutral_capture_markers(t.capture, t.markers, "neutral.trc");
  for (int m = 0; m < 12; ++m) EXPECT_EQ(n.row(m), t.capture.frames[0].row(11 - m)) << m;
}

TEST(NeutralCapture, ATakeIsAlignedAndAveragedSoItsNoiseFalls) {
  const NeutralTake t = neutral_take(64, 0.05, 2);
  const Positions n = neutral_capture_markers(t.capture, t.markers, "neutral.trc");
  Positions first(12, 3);
  for (int m = 0; m < 12; ++m) first.row(m) = t.capture.frames[0].row(11 - m);
  // One frame's error is the noise (0.05 cm per axis, about 0.087 RMS); the head moves by up to
  // 3° and 2 mm in the take, so averaging without the fit would be worse than one frame. The mean
  // of the fitted frames sits in the first frame's pose up to the fit's own noise: compared after
  // a rigid fit, its error falls about as 1/√64.
  const double single = rms(first, t.truth);
  const Positions fitted = fit_rigid(n, t.truth).apply(n);
  EXPECT_LT(rms(fitted, t.truth), single / 4) << single;
  EXPECT_LT(rms(n, t.truth), single / 2);  // and it stays in the first frame's pose
}

TEST(NeutralCapture, GapsAreLeftOutAndAMarkerWithoutDataIsNamed) {
  NeutralTake t = neutral_take(20, 0.02, 3);
  // Marker c3 is dropped in frames 1–10 (frame numbers 2–11): its mean comes from the others.
  t.capture.gap_fills.push_back({"c3", 2, 11, "dropped"});
  for (int f = 1; f <= 10; ++f)
    t.capture.frames[static_cast<size_t>(f)].row(11 - 3).setConstant(1e3);
  const Positions n = neutral_capture_markers(t.capture, t.markers, "neutral.trc");
  EXPECT_LT((n.row(3) - t.truth.row(3)).norm(), 0.1);
  t.capture.gap_fills.push_back({"c5", 1, 20, "dropped"});
  try {
    neutral_capture_markers(t.capture, t.markers, "neutral.trc");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("neutral.trc"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'c5'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fg
