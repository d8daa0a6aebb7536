#include "core/head_stabilisation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/rigid_fit.hpp"

namespace fg {
namespace {

// 12 markers on a face-sized blob, 2 shapes; shape 0 also moves the 4 stable markers (an eye
// corner in a blink), shape 1 does not. Every frame is a known expression under a known head pose.
struct MovingHead {
  Positions neutral;
  Eigen::MatrixXd B;                       // #36×2
  std::vector<Positions> truth, captured;  // head frame; as captured
  std::vector<int> stable = {0, 1, 2, 3};
  MovingHead() {
    std::mt19937 random(3);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    neutral.resize(12, 3);
    for (Eigen::Index i = 0; i < neutral.size(); ++i) neutral.data()[i] = 5 * unit(random);
    B.resize(36, 2);
    for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = 0.8 * unit(random);
    for (int i = 0; i < 4; ++i) B.block(3 * i, 1, 3, 1).setZero();  // the stable markers
    for (int f = 0; f < 20; ++f) {
      const Eigen::Vector2d w(0.5 + 0.5 * std::sin(0.7 * f), 0.5 + 0.4 * std::cos(0.3 * f));
      const Eigen::VectorXd d = B * w;
      truth.push_back(neutral + Eigen::Map<const Positions>(d.data(), 12, 3));
      RigidTransform head;
      head.rotation =
          Eigen::AngleAxisd(0.1 * std::sin(0.5 * f), Eigen::Vector3d::UnitY()).toRotationMatrix();
      head.translation = Eigen::RowVector3d(0.3 * std::sin(0.2 * f), 0.1 * f / 20.0, 0);
      captured.push_back(head.apply(truth.back()));
    }
  }
  double worst_error(const std::vector<Positions>& frames) const {
    double worst = 0;
    for (size_t f = 0; f < frames.size(); ++f)
      worst = std::max(worst, (frames[f] - truth[f]).rowwise().norm().maxCoeff());
    return worst;
  }
};

ShapeRelations two_shapes() {
  return resolve_shape_relations(RigDescription{}, {"blink", "smile"});
}

TEST(HeadStabilisation, StableMarkersThatMoveWithTheExpressionAreFittedWhereItPutsThem) {
  const MovingHead h;
  const double plain = h.worst_error(remove_rigid_motion(h.captured, h.neutral, h.stable));
  ASSERT_GT(plain, 0.1)
      << "the blink moves the stable markers: the plain fit takes it for head motion";
  const ExpressionStabilisation s =
      stabilise_with_expression(h.captured, h.neutral, h.stable, {}, h.B, two_shapes(), {});
  EXPECT_TRUE(s.converged) << s.rounds << " rounds, last change " << s.last_change;
  EXPECT_LT(h.worst_error(s.frames), 1e-3 * plain);
}

TEST(HeadStabilisation, LeftOutMarkersTakeNoPart) {
  MovingHead h;
  std::vector<std::vector<int>> left_out(h.captured.size());
  left_out[5] = {1, 7};  // a stable marker and another one, occluded in frame 5
  h.captured[5].row(1) << 1e3, 1e3, 1e3;
  h.captured[5].row(7) << -1e3, 0, 0;
  const ExpressionStabilisation s =
      stabilise_with_expression(h.captured, h.neutral, h.stable, left_out, h.B, two_shapes(), {});
  for (size_t f = 0; f < s.frames.size(); ++f) {
    Positions mine = s.frames[f], truth = h.truth[f];
    if (f == 5) mine.row(1) = truth.row(1), mine.row(7) = truth.row(7);
    EXPECT_LT((mine - truth).rowwise().norm().maxCoeff(), 1e-3) << "frame " << f;
  }
}

}  // namespace
}  // namespace fg
