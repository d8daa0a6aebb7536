// Per-vertex weights of the dense fit (RetargetOptions::dense_mask): the masked fit is the
// least-squares problem with each vertex's rows scaled by √weight (0 leaves the vertex out), and
// the mask file's reader names the file, the line and the count on errors.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/vertex_mask.hpp"
#include "core/retarget.hpp"
#include "core/retarget_stages.hpp"
#include "core/shape_weights.hpp"
#include "core/surface_correspondence.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

// A dense source whose deltas are D (#3V×#F, rows 3v + axis): the identity correspondence onto
// frames that are D's columns, from a zero neutral.
DenseSource dense_source_of(const Eigen::MatrixXd& D, const Eigen::VectorXd& vertex_weights) {
  const int V = static_cast<int>(D.rows() / 3);
  auto source = std::make_shared<Animation>();
  for (Eigen::Index f = 0; f < D.cols(); ++f) {
    source->frame_numbers.push_back(static_cast<int>(f));
    source->frames.push_back(Eigen::Map<const Positions>(D.col(f).data(), V, 3));
  }
  DenseSource dense;
  dense.correspondence = identity_correspondence(V);
  dense.source = std::move(source);
  dense.neutral = Positions::Zero(V, 3);
  dense.vertex_weights = vertex_weights;
  return dense;
}

struct MaskedProblem {
  Rig rig = testing::grid_rig(4);  // 25 vertices, 3 shapes
  Eigen::MatrixXd D;               // #3V×#F the source deltas
  Eigen::VectorXd vertex_weights;  // #V
  Eigen::MatrixXd B;               // #3V×#K
  MaskedProblem() {
    const Eigen::Index rows = 3 * rig.num_vertices(), F = 7;
    B.resize(rows, rig.num_shapes());
    for (int k = 0; k < rig.num_shapes(); ++k)
      B.col(k) = Eigen::Map<const Eigen::VectorXd>(rig.deltas[static_cast<size_t>(k)].data(), rows);
    // Frames the rig can make, beyond its bounds on some shapes, plus noise: the bounds bind.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> weight(-0.3, 1.4), noise(-0.02, 0.02);
    Eigen::MatrixXd W(rig.num_shapes(), F);
    for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = weight(rng);
    D = B * W;
    for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] += noise(rng);
    rig.description.shapes["jawOpen"].max = 0.8;
    std::uniform_real_distribution<double> mask(0.0, 2.0);
    vertex_weights.resize(rig.num_vertices());
    for (Eigen::Index v = 0; v < vertex_weights.size(); ++v)
      vertex_weights[v] = v % 4 == 1 ? 0.0 : mask(rng);
  }
  Eigen::MatrixXd solve(const WeightSolveOptions& o = {}) const {
    return solve_dense_weights(dense_source_of(D, vertex_weights), rig, o);
  }
};

TEST(DenseMask, TheMaskedFitIsTheStackedWeightedProblem) {
  const MaskedProblem p;
  WeightSolveOptions o;
  o.l2 = 1e-3;
  o.temporal = 0.1;
  const Eigen::MatrixXd W = p.solve(o);
  // The stacked problem: only the vertices the mask keeps, their rows scaled by √m_v.
  std::vector<Eigen::Index> kept;
  for (Eigen::Index v = 0; v < p.vertex_weights.size(); ++v)
    if (p.vertex_weights[v] > 0) kept.push_back(v);
  ASSERT_LT(kept.size(), static_cast<size_t>(p.rig.num_vertices()));
  const Eigen::Index n = static_cast<Eigen::Index>(kept.size());
  Eigen::MatrixXd Bs(3 * n, p.B.cols()), Ds(3 * n, p.D.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double root = std::sqrt(p.vertex_weights[kept[static_cast<size_t>(i)]]);
    Bs.middleRows(3 * i, 3) = root * p.B.middleRows(3 * kept[static_cast<size_t>(i)], 3);
    Ds.middleRows(3 * i, 3) = root * p.D.middleRows(3 * kept[static_cast<size_t>(i)], 3);
  }
  const Eigen::MatrixXd expected =
      solve_shape_weights(Bs, Ds, o, resolve_shape_relations(p.rig.description, p.rig.shape_names));
  ASSERT_EQ(W.rows(), expected.rows());
  EXPECT_LE((W - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LE(W.col(p.rig.find_shape("jawOpen")).maxCoeff(), 0.8);  // the limits still hold

  // What lies under a weight of 0 does not matter.
  MaskedProblem moved;
  for (Eigen::Index v = 0; v < moved.vertex_weights.size(); ++v)
    if (moved.vertex_weights[v] == 0) moved.D.middleRows(3 * v, 3).setConstant(5.0);
  EXPECT_LE((moved.solve(o) - W).cwiseAbs().maxCoeff(), 1e-12);

  // And the mask changes the answer: without it the fit sees those vertices.
  MaskedProblem plain = moved;
  plain.vertex_weights.resize(0);
  EXPECT_GT((plain.solve(o) - W).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(DenseMask, UnitWeightsAreThePlainFitBitForBit) {
  MaskedProblem p;
  p.vertex_weights.setOnes();
  MaskedProblem plain = p;
  plain.vertex_weights.resize(0);
  EXPECT_EQ(p.solve(), plain.solve());
  // A mask of the wrong size is refused, naming the option.
  p.vertex_weights.resize(4);
  p.vertex_weights.setOnes();
  EXPECT_INPUT_ERROR(p.solve(), "dense_mask");
}

TEST(DenseMask, RetargetRefusesAMaskFileItCannotRead) {
  RetargetOptions o;
  o.dense_mask.path = "face.mask";
  EXPECT_INPUT_ERROR(retarget(RetargetCase{}, o), "dense_mask 'face.mask'");
}

TEST(VertexMask, ReadsOneWeightPerVertexAndNamesTheFileOnErrors) {
  testing::TempFolder dir;
  const auto file = dir / "mouth.mask";
  write_file_atomically(file, std::string("# mouth region\n1\n0.5\n\n0\n2\n"));
  EXPECT_EQ(read_vertex_mask(file, 4), (Eigen::Vector4d(1, 0.5, 0, 2)));
  EXPECT_INPUT_ERROR(read_vertex_mask(file, 5),
                     file.string() + ": 4 weights, but the mesh has 5 vertices");
  write_file_atomically(file, std::string("1\n-0.5\n"));
  EXPECT_INPUT_ERROR(read_vertex_mask(file, 2), file.string() + ":2: weight -0.5 must be");
  write_file_atomically(file, std::string("1\nabc\n"));
  EXPECT_INPUT_ERROR(read_vertex_mask(file, 2), file.string() + ":2: 'abc' is not a weight");
  write_file_atomically(file, std::string("0\n0\n"));
  EXPECT_INPUT_ERROR(read_vertex_mask(file, 2), "every weight is 0");
  EXPECT_INPUT_ERROR(read_vertex_mask(dir / "missing.mask", 2), "missing.mask");

  const Eigen::Vector3d weights(0.1, 1.0 / 3.0, 7);
  write_vertex_mask(file, weights);
  EXPECT_EQ(read_vertex_mask(file, 3), weights);  // exact digits
}

}  // namespace
}  // namespace fg
