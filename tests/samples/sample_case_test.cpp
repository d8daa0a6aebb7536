// The procedural sample case in memory: determinism, mesh quality, proportions, markers,
// localised shapes, the use of the missing shapes and the ground truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/error.hpp"
#include "samples/face_animation.hpp"
#include "samples/sample_case.hpp"

namespace {

using fg::Positions;
using fg::samples::SampleCase;
using fg::samples::SampleOptions;

const SampleCase& sample_seed1() {
  static const SampleCase sample = fg::samples::make_sample_case(SampleOptions{});
  return sample;
}

bool bitwise_equal(const Positions& a, const Positions& b) {
  return a.rows() == b.rows() && (a.array() == b.array()).all();
}

// Undirected edge → number of faces using it.
std::map<std::pair<int, int>, int> edge_use(const fg::Mesh& mesh) {
  std::map<std::pair<int, int>, int> use;
  const auto offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int n = mesh.face_sizes[size_t(f)];
    for (int k = 0; k < n; ++k) {
      int a = mesh.face_vertices[size_t(offsets[size_t(f)] + k)];
      int b = mesh.face_vertices[size_t(offsets[size_t(f)] + (k + 1) % n)];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  }
  return use;
}

// The boundary loops of a mesh as vertex lists; fails the test if a boundary vertex does not
// have exactly two boundary edges (a non-manifold vertex).
std::vector<std::vector<int>> boundary_loops(const fg::Mesh& mesh) {
  std::map<int, std::vector<int>> next;
  for (const auto& [edge, count] : edge_use(mesh)) {
    if (count != 1) continue;
    next[edge.first].push_back(edge.second);
    next[edge.second].push_back(edge.first);
  }
  std::vector<std::vector<int>> loops;
  std::set<int> seen;
  for (const auto& [start, neighbours] : next) {
    EXPECT_EQ(neighbours.size(), 2u) << "boundary vertex " << start << " is not manifold";
    if (seen.count(start)) continue;
    std::vector<int> loop;
    int previous = -1, current = start;
    while (!seen.count(current)) {
      seen.insert(current);
      loop.push_back(current);
      const auto& n = next[current];
      const int go = n[0] != previous ? n[0] : n[1];
      previous = current;
      current = go;
    }
    loops.push_back(loop);
  }
  return loops;
}

Eigen::RowVector3d centroid(const Positions& V, const std::vector<int>& loop) {
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int i : loop) c += V.row(i);
  return c / double(loop.size());
}

int marker_vertex(const fg::MarkerSet& markers, const std::string& name) {
  for (const auto& m : markers.markers)
    if (m.name == name) return m.target_vertex;
  ADD_FAILURE() << "no marker " << name;
  return 0;
}

struct FaceMeasures {
  double face_width, eye_spacing, nose_length, jaw_height;
};

// Measured on the mesh itself: the openings are found as boundary loops.
FaceMeasures measure(const fg::Mesh& mesh, const fg::MarkerSet& markers) {
  auto loops = boundary_loops(mesh);
  EXPECT_EQ(loops.size(), 4u);
  std::sort(loops.begin(), loops.end(),
            [](const auto& a, const auto& b) { return a.size() > b.size(); });  // rim first
  std::vector<Eigen::RowVector3d> openings;
  for (size_t l = 1; l < loops.size(); ++l) openings.push_back(centroid(mesh.V, loops[l]));
  std::sort(openings.begin(), openings.end(),
            [](const auto& a, const auto& b) { return a.y() < b.y(); });  // mouth first
  FaceMeasures m;
  m.face_width = mesh.V.col(0).maxCoeff() - mesh.V.col(0).minCoeff();
  m.eye_spacing = (openings[1] - openings[2]).norm();
  m.nose_length = mesh.V(marker_vertex(markers, "nose_bridge"), 1) -
                  mesh.V(marker_vertex(markers, "nose_tip"), 1);
  m.jaw_height = openings[0].y() - mesh.V.col(1).minCoeff();
  return m;
}

double max_row_norm(const Positions& P, const std::vector<int>& rows) {
  double m = 0.0;
  for (int i : rows) m = std::max(m, P.row(i).norm());
  return m;
}

TEST(SampleCase, SameSeedIsBitIdenticalAndAnotherSeedDiffers) {
  const SampleCase& a = sample_seed1();
  const SampleCase b = fg::samples::make_sample_case(SampleOptions{});
  EXPECT_TRUE(bitwise_equal(a.source_rig.neutral.V, b.source_rig.neutral.V));
  EXPECT_TRUE(bitwise_equal(a.target_rig.neutral.V, b.target_rig.neutral.V));
  for (int k = 0; k < a.source_rig.num_shapes(); ++k) {
    EXPECT_TRUE(bitwise_equal(a.source_rig.deltas[size_t(k)], b.source_rig.deltas[size_t(k)]));
    EXPECT_TRUE(
        bitwise_equal(a.target_truth_rig.deltas[size_t(k)], b.target_truth_rig.deltas[size_t(k)]));
  }
  for (int f = 0; f < a.source.num_frames(); ++f) {
    EXPECT_TRUE(bitwise_equal(a.source.frames[size_t(f)], b.source.frames[size_t(f)]));
    EXPECT_TRUE(bitwise_equal(a.truth.frames[size_t(f)], b.truth.frames[size_t(f)]));
  }
  EXPECT_TRUE(fg::same_topology(a.source_rig.neutral, b.source_rig.neutral));

  SampleOptions other;
  other.seed = 2;
  const SampleCase c = fg::samples::make_sample_case(other);
  EXPECT_FALSE(bitwise_equal(a.source_rig.neutral.V, c.source_rig.neutral.V));
  EXPECT_FALSE(bitwise_equal(a.target_rig.neutral.V, c.target_rig.neutral.V));
  EXPECT_GT((a.source_weights.W - c.source_weights.W).cwiseAbs().maxCoeff(), 0.1);
}

TEST(SampleCase, MeshesAreLargeQuadMeshesWithoutNaN) {
  const SampleCase& s = sample_seed1();
  for (const fg::Rig* rig : {&s.source_rig, &s.target_rig, &s.target_truth_rig}) {
    EXPECT_GE(rig->num_vertices(), 5000);
    for (int size : rig->neutral.face_sizes) ASSERT_EQ(size, 4);
    EXPECT_NO_THROW(rig->validate("sample rig"));  // includes finiteness of every delta
    // Every vertex is used by some face.
    std::vector<int> used(size_t(rig->num_vertices()), 0);
    for (int v : rig->neutral.face_vertices) used[size_t(v)] = 1;
    EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  }
  EXPECT_TRUE(fg::same_topology(s.source_rig.neutral, s.target_rig.neutral));
  for (const auto& frame : s.source.frames) EXPECT_TRUE(frame.allFinite());
  for (const auto& frame : s.truth.frames) EXPECT_TRUE(frame.allFinite());
}

TEST(SampleCase, MeshIsManifoldWithRimTwoEyesAndMouth) {
  const SampleCase& s = sample_seed1();
  for (const auto& [edge, count] : edge_use(s.target_rig.neutral))
    ASSERT_LE(count, 2) << "edge " << edge.first << "-" << edge.second;
  EXPECT_EQ(boundary_loops(s.target_rig.neutral).size(), 4u);  // rim + 2 eyes + mouth

  // No quad folds or collapses: positive area in the canonical domain and in 3D.
  const fg::Mesh& mesh = s.source_rig.neutral;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int* q = &mesh.face_vertices[size_t(4 * f)];
    for (int t = 0; t < 2; ++t) {
      const int a = q[0], b = q[1 + t], c = q[2 + t];
      const Eigen::RowVector2d ab = s.grid.uv.row(b) - s.grid.uv.row(a);
      const Eigen::RowVector2d ac = s.grid.uv.row(c) - s.grid.uv.row(a);
      ASSERT_GT(ab.x() * ac.y() - ab.y() * ac.x(), 1e-7) << "face " << f;
      const Eigen::Vector3d e1 = (mesh.V.row(b) - mesh.V.row(a)).transpose();
      const Eigen::Vector3d e2 = (mesh.V.row(c) - mesh.V.row(a)).transpose();
      ASSERT_GT(e1.cross(e2).norm(), 1e-6) << "face " << f;
    }
  }
}

TEST(SampleCase, ProportionsDifferAlongTheNamedMeasuresNotByAUniformScale) {
  const SampleCase& s = sample_seed1();
  const FaceMeasures src = measure(s.source_rig.neutral, s.markers);
  const FaceMeasures tgt = measure(s.target_rig.neutral, s.markers);
  const std::vector<std::pair<const char*, double>> ratios = {
      {"face width", tgt.face_width / src.face_width},
      {"eye spacing", tgt.eye_spacing / src.eye_spacing},
      {"nose length", tgt.nose_length / src.nose_length},
      {"jaw height", tgt.jaw_height / src.jaw_height}};
  double lo = 1e9, hi = 0.0;
  for (const auto& [name, r] : ratios) {
    EXPECT_GT(std::abs(r - 1.0), 0.08) << name << " ratio " << r << " is almost 1";
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  EXPECT_GT(hi / lo, 1.35) << "the target is nearly a uniform scale of the source";
  // Each measure differs from the face-width scale by a margin of its own.
  for (size_t i = 1; i < ratios.size(); ++i)
    EXPECT_GT(std::abs(ratios[i].second / ratios[0].second - 1.0), 0.05) << ratios[i].first;
}

TEST(SampleCase, RigsHaveTheExpectedShapesAndTheTargetLacksSome) {
  const SampleCase& s = sample_seed1();
  EXPECT_GE(s.target_rig.num_shapes(), 12);
  EXPECT_GE(s.missing_shapes.size(), 4u);
  EXPECT_EQ(s.source_rig.num_shapes(), s.target_rig.num_shapes() + int(s.missing_shapes.size()));
  for (const char* name : {"jawOpen", "mouthSmile_L", "mouthSmile_R", "mouthFrown_L",
                           "browOuterUp_L", "eyeBlink_L", "eyeBlink_R", "mouthStretch_L"}) {
    EXPECT_GE(s.target_rig.find_shape(name), 0) << name;
    EXPECT_GE(s.source_rig.find_shape(name), 0) << name;
  }
  for (const std::string& name : s.missing_shapes) {
    EXPECT_LT(s.target_rig.find_shape(name), 0) << name;
    EXPECT_GE(s.source_rig.find_shape(name), 0) << name;
    EXPECT_GE(s.target_truth_rig.find_shape(name), 0) << name;
  }
  // The target's shapes are its own: same names, different displacements from the source's.
  const int jaw = s.source_rig.find_shape("jawOpen");
  EXPECT_GT((s.source_rig.deltas[size_t(jaw)] - s.target_rig.deltas[size_t(jaw)]).norm(), 1.0);
}

TEST(SampleCase, ShapesAreLocalised) {
  const SampleCase& s = sample_seed1();
  const fg::Rig& rig = s.target_truth_rig;
  const std::vector<int> upper = rig.regions.vertices_of(rig.regions.find("upper"));
  const std::vector<int> lower = rig.regions.vertices_of(rig.regions.find("lower"));
  std::vector<int> all(size_t(rig.num_vertices()));
  for (size_t i = 0; i < all.size(); ++i) all[i] = int(i);
  for (const fg::Rig* r : {&s.source_rig, &s.target_truth_rig}) {
    for (int k = 0; k < r->num_shapes(); ++k) {
      const Positions& d = r->deltas[size_t(k)];
      const double peak = max_row_norm(d, all);
      EXPECT_GT(peak, 0.2) << r->shape_names[size_t(k)] << " barely moves";
      int moving = 0;
      for (Eigen::Index i = 0; i < d.rows(); ++i) moving += d.row(i).norm() > 1e-3 * peak;
      EXPECT_LT(moving, d.rows() / 2) << r->shape_names[size_t(k)] << " is a global warp";
    }
  }
  auto delta = [&](const char* name) { return rig.deltas[size_t(rig.find_shape(name))]; };
  for (const char* name : {"eyeBlink_L", "eyeBlink_R", "browOuterUp_L", "browInnerUp"})
    EXPECT_LT(max_row_norm(delta(name), lower), 1e-3 * max_row_norm(delta(name), upper)) << name;
  for (const char* name : {"jawOpen", "mouthPucker", "mouthSmile_L", "cheekPuff_R"})
    EXPECT_LT(max_row_norm(delta(name), upper), 0.25 * max_row_norm(delta(name), lower)) << name;
  // Above the nose the jaw moves nothing at all.
  std::vector<int> above_nose;
  const double nose_tip_y = rig.neutral.V(marker_vertex(s.markers, "nose_tip"), 1);
  for (int i : all)
    if (rig.neutral.V(i, 1) > nose_tip_y) above_nose.push_back(i);
  EXPECT_LT(max_row_norm(delta("jawOpen"), above_nose), 1e-3 * max_row_norm(delta("jawOpen"), all));
  // A left-side shape leaves the right side (a fifth of the face width right of the midline)
  // still.
  const double right_edge =
      -0.2 * (rig.neutral.V.col(0).maxCoeff() - rig.neutral.V.col(0).minCoeff());
  std::vector<int> right_side;
  for (int i : all)
    if (rig.neutral.V(i, 0) < right_edge) right_side.push_back(i);
  for (const char* name : {"eyeBlink_L", "mouthSmile_L", "cheekPuff_L", "noseSneer_L"})
    EXPECT_EQ(max_row_norm(delta(name), right_side), 0.0) << name;
}

TEST(SampleCase, FacesAreSymmetricAndRightShapesMirrorLeftOnes) {
  const SampleCase& s = sample_seed1();
  // Mirror partner of each vertex, by its canonical coordinates.
  std::map<std::pair<long, long>, int> by_uv;
  auto key = [](double u, double v) {
    return std::pair{std::lround(u * 1e7), std::lround(v * 1e7)};
  };
  for (Eigen::Index i = 0; i < s.grid.uv.rows(); ++i)
    by_uv[key(s.grid.uv(i, 0), s.grid.uv(i, 1))] = int(i);
  std::vector<int> mirror(size_t(s.grid.uv.rows()), -1);
  for (Eigen::Index i = 0; i < s.grid.uv.rows(); ++i) {
    const auto it = by_uv.find(key(-s.grid.uv(i, 0), s.grid.uv(i, 1)));
    ASSERT_NE(it, by_uv.end()) << "vertex " << i << " has no mirror partner";
    mirror[size_t(i)] = it->second;
  }
  const Eigen::RowVector3d flip(-1.0, 1.0, 1.0);
  for (const fg::Rig* rig : {&s.source_rig, &s.target_truth_rig}) {
    const Positions& V = rig->neutral.V;
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      ASSERT_LT((V.row(mirror[size_t(i)]) - V.row(i).cwiseProduct(flip)).norm(), 1e-9) << i;
    for (const char* side :
         {"mouthSmile", "eyeBlink", "browOuterUp", "cheekPuff", "mouthStretch"}) {
      const int left = rig->find_shape(std::string(side) + "_L");
      const int right = rig->find_shape(std::string(side) + "_R");
      ASSERT_GE(left, 0);
      ASSERT_GE(right, 0);
      double worst = 0.0;
      for (Eigen::Index i = 0; i < V.rows(); ++i)
        worst = std::max(worst, (rig->deltas[size_t(right)].row(mirror[size_t(i)]) -
                                 rig->deltas[size_t(left)].row(i).cwiseProduct(flip))
                                    .norm());
      EXPECT_LT(worst, 1e-9) << side;
    }
  }
}

TEST(SampleCase, MarkersArePaperCountsOnValidDistinctVertices) {
  const SampleCase& s = sample_seed1();
  EXPECT_EQ(s.markers.indices_in_region("upper").size(), 24u);
  EXPECT_EQ(s.markers.indices_in_region("lower").size(), 30u);
  EXPECT_NO_THROW(s.markers.validate("sample markers", s.source_rig.num_vertices(),
                                     s.target_rig.num_vertices()));
  std::set<int> source_vertices, target_vertices;
  const fg::Regions& regions = s.target_rig.regions;
  for (const fg::Marker& m : s.markers.markers) {
    ASSERT_GE(m.source_vertex, 0);
    ASSERT_LT(m.target_vertex, s.target_rig.num_vertices());
    EXPECT_TRUE(source_vertices.insert(m.source_vertex).second) << m.name;
    EXPECT_TRUE(target_vertices.insert(m.target_vertex).second) << m.name;
    EXPECT_EQ(regions.names[size_t(regions.vertex_region[size_t(m.target_vertex)])], m.region)
        << m.name << " lies outside its region";
  }
  // Left markers sit at +x, right ones at -x, on both characters.
  for (const fg::Marker& m : s.markers.markers) {
    const char side = m.name.back();
    if (m.name.size() < 2 || m.name[m.name.size() - 2] != '_') continue;
    for (const fg::Rig* rig : {&s.source_rig, &s.target_rig})
      EXPECT_GT((side == 'L' ? 1 : -1) * rig->neutral.V(m.target_vertex, 0), 0.1) << m.name;
  }
}

TEST(SampleCase, MissingShapesAreReallyUsedInTheirPeakFrames) {
  const SampleCase& s = sample_seed1();
  const fg::Weights& w = s.source_weights;
  EXPECT_EQ(s.source.num_frames(), 100);
  EXPECT_EQ(w.num_frames(), 100);
  EXPECT_GE(w.W.minCoeff(), 0.0);
  EXPECT_LE(w.W.maxCoeff(), 1.0);
  for (const std::string& name : s.missing_shapes) {
    const int k = w.find_shape(name);
    const auto peaks = fg::samples::weight_peaks(w, k, 0.5);
    ASSERT_FALSE(peaks.empty()) << name << " never peaks";
    for (const auto& peak : peaks) {
      const int f = peak.frame - 1;
      EXPECT_DOUBLE_EQ(w.W(f, k), peak.weight);
      // Without that shape the source frame would look visibly different.
      Eigen::VectorXd without = w.W.row(f).transpose();
      without[k] = 0.0;
      const Positions difference = s.source.frames[size_t(f)] - s.source_rig.evaluate(without);
      EXPECT_GT(difference.rowwise().norm().maxCoeff(), 0.25) << name << " at frame " << peak.frame;
    }
  }
  // Curves are smooth: no frame-to-frame jump above 0.35.
  for (int f = 1; f < w.num_frames(); ++f)
    EXPECT_LT((w.W.row(f) - w.W.row(f - 1)).cwiseAbs().maxCoeff(), 0.35) << "frame " << f + 1;
}

TEST(SampleCase, MissingShapesAreOutsideTheSpanOfTheTargetRigAtTheMarkers) {
  // The paper's premise: what the target lacks cannot be rebuilt from what it has.
  const SampleCase& s = sample_seed1();
  const std::vector<int> markers = s.markers.target_vertices();
  auto at_markers = [&](const Positions& delta) {
    Eigen::VectorXd out(3 * Eigen::Index(markers.size()));
    for (size_t m = 0; m < markers.size(); ++m)
      out.segment<3>(3 * Eigen::Index(m)) = delta.row(markers[m]).transpose();
    return out;
  };
  Eigen::MatrixXd B(3 * Eigen::Index(markers.size()), s.target_rig.num_shapes());
  for (int k = 0; k < s.target_rig.num_shapes(); ++k)
    B.col(k) = at_markers(s.target_rig.deltas[size_t(k)]);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(B);
  for (const std::string& name : s.missing_shapes) {
    const Eigen::VectorXd d =
        at_markers(s.target_truth_rig.deltas[size_t(s.target_truth_rig.find_shape(name))]);
    const double relative_residual = (B * qr.solve(d) - d).norm() / d.norm();
    EXPECT_GT(relative_residual, 0.3) << name << " is nearly a combination of the target shapes";
  }
}

TEST(SampleCase, GroundTruthIsTargetNeutralPlusWeightedTargetDeltas) {
  const SampleCase& s = sample_seed1();
  ASSERT_EQ(s.truth.num_frames(), s.source_weights.num_frames());
  for (int f = 0; f < s.truth.num_frames(); ++f) {
    Positions expected = s.target_truth_rig.neutral.V;
    for (int k = 0; k < s.target_truth_rig.num_shapes(); ++k)
      expected += s.source_weights.W(f, k) * s.target_truth_rig.deltas[size_t(k)];
    EXPECT_LT((expected - s.truth.frames[size_t(f)]).cwiseAbs().maxCoeff(), 1e-12);
  }
  // The target rig's shapes are the truth rig's, and the neutral is shared.
  EXPECT_TRUE(bitwise_equal(s.target_rig.neutral.V, s.target_truth_rig.neutral.V));
  for (int k = 0; k < s.target_rig.num_shapes(); ++k) {
    const int t = s.target_truth_rig.find_shape(s.target_rig.shape_names[size_t(k)]);
    EXPECT_TRUE(
        bitwise_equal(s.target_rig.deltas[size_t(k)], s.target_truth_rig.deltas[size_t(t)]));
  }
}

TEST(SampleCase, RejectsBadOptions) {
  SampleOptions bad;
  bad.frames = 0;
  EXPECT_THROW(fg::samples::make_sample_case(bad), fg::InputError);
  bad = SampleOptions{};
  bad.jitter = 0.5;
  EXPECT_THROW(fg::samples::make_sample_case(bad), fg::InputError);
  fg::samples::FaceProportions squashed = fg::samples::sample_source_proportions();
  squashed.eye_half_spacing = 20.0;  // eyes outside the face
  EXPECT_THROW(fg::samples::FaceCharacter(fg::samples::FaceLayout{}, squashed), fg::InputError);
}

}  // namespace
