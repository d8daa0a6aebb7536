#include "core/tps.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "core/error.hpp"
#include "core/io/obj.hpp"

namespace {

fg::Positions random_points(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  fg::Positions P(n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) P(i, a) = scale * uniform(rng);
  return P;
}

// A smooth non-affine deformation (a stand-in for a change of face proportions).
fg::Positions bend(const fg::Positions& P) {
  fg::Positions Q = P;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    Q(i, 0) = 1.1 * P(i, 0) + 0.15 * std::sin(2.0 * P(i, 1));
    Q(i, 1) = 0.9 * P(i, 1) + 0.1 * P(i, 0) * P(i, 2);
    Q(i, 2) = P(i, 2) + 0.2 * P(i, 0) * P(i, 0) + 0.3;
  }
  return Q;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const fg::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Tps, InterpolatesTheMarkersExactly) {
  std::mt19937 rng(1);
  const fg::Positions from = random_points(40, rng, 10.0);
  const fg::Positions to = bend(from);
  const fg::TpsWarp warp = fg::fit_tps(from, to);
  EXPECT_LT((fg::apply_tps(warp, from) - to).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((warp.sources() - from).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Tps, ReproducesAffineMapsEverywhere) {
  std::mt19937 rng(2);
  const fg::Positions from = random_points(25, rng, 5.0);
  Eigen::Matrix3d A;
  A << 1.2, 0.1, -0.3, 0.0, 0.8, 0.2, 0.4, -0.1, 1.1;
  const Eigen::RowVector3d t(3.0, -1.0, 2.0);
  const auto affine = [&](const fg::Positions& P) -> fg::Positions {
    return (P * A.transpose()).rowwise() + t;
  };
  const fg::TpsWarp warp = fg::fit_tps(from, affine(from));
  EXPECT_LT(warp.kernel_weights.cwiseAbs().maxCoeff(), 1e-10);
  const fg::Positions elsewhere = random_points(500, rng, 8.0);
  EXPECT_LT((fg::apply_tps(warp, elsewhere) - affine(elsewhere)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Tps, RegularisationSmoothsAndIsUnitFree) {
  std::mt19937 rng(3);
  const fg::Positions from = random_points(30, rng);
  const fg::Positions to = bend(from) + 0.01 * random_points(30, rng);
  double previous = 0.0;
  for (double lambda : {1e-4, 1e-2, 1.0}) {
    const fg::TpsWarp warp = fg::fit_tps(from, to, {lambda});
    const double misfit = (fg::apply_tps(warp, from) - to).norm();
    EXPECT_GT(misfit, previous) << "λ " << lambda;
    previous = misfit;
    // Same λ in centimetres and in metres: the same warp up to the change of unit.
    const fg::TpsWarp scaled = fg::fit_tps(100.0 * from, 100.0 * to, {lambda});
    const fg::Positions probe = random_points(50, rng);
    EXPECT_LT((fg::apply_tps(scaled, 100.0 * probe) - 100.0 * fg::apply_tps(warp, probe))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9)
        << "λ " << lambda;
  }
}

TEST(Tps, RejectsDegenerateMarkersWithClearMessages) {
  std::mt19937 rng(4);
  const fg::Positions three = random_points(3, rng);
  EXPECT_NE(message_of([&] { fg::fit_tps(three, three); }).find("at least 4"), std::string::npos);

  fg::Positions planar = random_points(12, rng);
  planar.col(2) = 0.3 * planar.col(0) - 0.2 * planar.col(1);  // all on one plane
  EXPECT_NE(message_of([&] { fg::fit_tps(planar, bend(planar)); }).find("coplanar"),
            std::string::npos);

  fg::Positions duplicated = random_points(12, rng);
  duplicated.row(7) = duplicated.row(3);
  const std::string msg = message_of([&] { fg::fit_tps(duplicated, bend(duplicated)); });
  EXPECT_NE(msg.find("3 and 7"), std::string::npos) << msg;
  // Regularisation makes duplicates well posed (they are averaged), and never NaN.
  const fg::TpsWarp smooth = fg::fit_tps(duplicated, bend(duplicated), {1e-3});
  EXPECT_TRUE(fg::apply_tps(smooth, duplicated).allFinite());

  fg::Positions nan = random_points(8, rng);
  nan(5, 1) = std::nan("");
  EXPECT_NE(message_of([&] { fg::fit_tps(nan, nan); }).find("marker 5"), std::string::npos);
  EXPECT_THROW(fg::fit_tps(random_points(8, rng), random_points(9, rng)), fg::InputError);
  EXPECT_THROW(fg::fit_tps(three, three, {-1.0}), fg::InputError);
}

TEST(Tps, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  const fg::Positions from = random_points(20, rng, 3.0);
  const fg::TpsWarp warp = fg::fit_tps(from, bend(from));
  const fg::Positions probe = random_points(20, rng, 3.0);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < probe.rows(); ++i) {
    const Eigen::RowVector3d x = probe.row(i);
    const Eigen::Matrix3d J = fg::tps_jacobian(warp, x);
    for (int b = 0; b < 3; ++b) {
      fg::Positions plus(1, 3), minus(1, 3);
      plus.row(0) = x;
      minus.row(0) = x;
      plus(0, b) += h;
      minus(0, b) -= h;
      const Eigen::RowVector3d column =
          (fg::apply_tps(warp, plus) - fg::apply_tps(warp, minus)).row(0) / (2 * h);
      EXPECT_LT((J.col(b).transpose() - column).norm(), 1e-6) << "point " << i << " axis " << b;
    }
  }
}

TEST(Tps, WarpRigWarpsEveryShapeAndRetakesTheDeltas) {
  std::mt19937 rng(6);
  fg::Rig rig;
  rig.neutral.V = random_points(700, rng, 5.0);  // several evaluation blocks
  rig.neutral.face_sizes = {3};
  rig.neutral.face_vertices = {0, 1, 2};
  for (int k = 0; k < 4; ++k) {
    fg::Positions delta = fg::Positions::Zero(700, 3);
    for (int v = k * 100; v < k * 100 + 250; ++v) delta.row(v) = 0.2 * random_points(1, rng);
    rig.add_shape_delta("shape" + std::to_string(k), delta, "test rig");
  }
  const fg::Positions markers = random_points(30, rng, 5.0);
  const fg::TpsWarp warp = fg::fit_tps(markers, bend(markers));
  const fg::Rig warped = fg::warp_rig(warp, rig);
  ASSERT_EQ(warped.num_shapes(), 4);
  EXPECT_EQ(warped.shape_names, rig.shape_names);
  EXPECT_TRUE(fg::same_topology(warped.neutral, rig.neutral));
  const fg::Positions warped_neutral = fg::apply_tps(warp, rig.neutral.V);
  EXPECT_LT((warped.neutral.V - warped_neutral).cwiseAbs().maxCoeff(), 1e-12);
  for (int k = 0; k < 4; ++k) {
    const fg::Positions expected = fg::apply_tps(warp, rig.shape_positions(k)) - warped_neutral;
    const fg::Positions& got = warped.deltas[static_cast<size_t>(k)];
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12) << "shape " << k;
    EXPECT_GT(got.cwiseAbs().maxCoeff(), 0.01) << "shape " << k;
    for (int v = 0; v < 700; ++v) {
      if (rig.deltas[static_cast<size_t>(k)].row(v).isZero(0.0)) {
        EXPECT_TRUE(got.row(v).isZero(0.0)) << "shape " << k << " vertex " << v;
      }
    }
  }
}

// Residuals measured in warped space come back through the true inverse, not the swapped fit:
// T(p + e) = T(p) + r to rounding, at points away from the markers.
TEST(Tps, InverseDisplacementUndoesTheWarpAwayFromMarkers) {
  std::mt19937 rng(7);
  const fg::Positions markers = random_points(40, rng, 10.0);
  const fg::TpsWarp warp = fg::fit_tps(markers, bend(markers / 10.0) * 10.0);
  const fg::Positions p = random_points(200, rng, 8.0);
  const fg::Positions r = 0.3 * random_points(200, rng);
  const fg::Positions e = fg::inverse_tps_displacement(warp, p, r);
  const fg::Positions goal = fg::apply_tps(warp, p) + r;
  const double error = (fg::apply_tps(warp, p + e) - goal).rowwise().norm().maxCoeff();
  EXPECT_LT(error, 1e-10);

  // The swapped fit alone is off between the markers (what the Newton steps correct).
  const fg::TpsWarp swapped = fg::fit_swapped_tps(warp);
  const fg::Positions e_swapped = fg::apply_tps(swapped, goal) - p;
  const double swapped_error =
      (fg::apply_tps(warp, p + e_swapped) - goal).rowwise().norm().maxCoeff();
  EXPECT_GT(swapped_error, 1e3 * error + 1e-6);

  // Same answer with the swapped fit handed in, and exact at the markers with r = 0.
  EXPECT_LT((fg::inverse_tps_displacement(warp, p, r, {}, &swapped) - e).cwiseAbs().maxCoeff(),
            1e-9);
  const fg::Positions zero = fg::inverse_tps_displacement(warp, markers, 0.0 * markers);
  EXPECT_LT(zero.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_THROW(fg::inverse_tps_displacement(warp, p, r.topRows(10)), fg::InputError);
}

// Real proportions: the ICT neutral's 68 landmarks warped onto another identity (the ICT
// source face). Light: three OBJs of 9409 vertices.
TEST(Tps, IctLandmarkWarpInvertsAcrossTheFace) {
  const std::filesystem::path ict = std::filesystem::path(FACEGRAPH_DATA_DIR) / "ict-face";
  if (!std::filesystem::exists(ict / "landmarks.json"))
    GTEST_SKIP() << "ICT data not found under " << ict;
  const fg::Positions neutral = fg::read_obj(ict / "generic_neutral_mesh.obj").V;
  const fg::Positions source =
      fg::read_obj(ict / "identity000.obj").V - fg::read_obj(ict / "identity002.obj").V + neutral;
  std::ifstream in(ict / "landmarks.json");
  const std::vector<int> landmarks = nlohmann::json::parse(in)["landmarks_multipie68"];
  fg::Positions from(68, 3), to(68, 3);
  for (int i = 0; i < 68; ++i) {
    from.row(i) = neutral.row(landmarks[static_cast<size_t>(i)]);
    to.row(i) = source.row(landmarks[static_cast<size_t>(i)]);
  }
  const fg::TpsWarp warp = fg::fit_tps(from, to);
  EXPECT_LT((fg::apply_tps(warp, from) - to).cwiseAbs().maxCoeff(), 1e-9);
  // Every 7th vertex of the face, displaced by up to ~2 mm (units are cm) in warped space.
  std::mt19937 rng(8);
  fg::Positions p(neutral.rows() / 7, 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p.row(i) = neutral.row(7 * i);
  const fg::Positions r = 0.2 * random_points(static_cast<int>(p.rows()), rng);
  const fg::Positions e = fg::inverse_tps_displacement(warp, p, r);
  const fg::Positions goal = fg::apply_tps(warp, p) + r;
  EXPECT_LT((fg::apply_tps(warp, p + e) - goal).rowwise().norm().maxCoeff(), 1e-9);
  const fg::TpsWarp swapped = fg::fit_swapped_tps(warp);
  const double swapped_error =
      (fg::apply_tps(warp, fg::apply_tps(swapped, goal)) - goal).rowwise().norm().maxCoeff();
  EXPECT_GT(swapped_error, 1e-4) << "the swapped fit alone would have been exact";
}

}  // namespace
