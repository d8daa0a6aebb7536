// Writes the ICT-FaceKit retargeting case of tests/support/ict_case.hpp (9409 vertices, 33 of the
// 53 expressions on the target, 180 frames of a real ARKit capture, ground truth) as a case folder
// (core/io/retarget_case.hpp, write_case), for whole-process comparisons such as
// bench/peer_numpy_retarget.py:
//   bench_write_ict_case DIR [--frames N] [--subdivide LEVELS]
// --subdivide: the same case on the face subdivided LEVELS times (core/subdivision.hpp; once is
// 37,280 vertices): one refinement operator S carries neutrals, deltas, source and truth frames
// alike (subdivision is linear), and each marker moves to the fine vertex its coarse vertex
// weighs most in (the vertex point that follows it).
// Skips with a message (exit 0, nothing written) when ../shared/data is absent.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/io/retarget_case.hpp"
#include "core/subdivision.hpp"
#include "tests/support/ict_case.hpp"

namespace {

// For every coarse vertex (column of S, #V_fine×#V), the fine vertex with its largest weight.
std::vector<int> fine_vertex_of_coarse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& S) {
  std::vector<int> fine(static_cast<size_t>(S.cols()), -1);
  std::vector<double> best(static_cast<size_t>(S.cols()), -1.0);
  for (Eigen::Index i = 0; i < S.outerSize(); ++i)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(S, i); it; ++it) {
      const auto c = static_cast<size_t>(it.col());
      if (it.value() > best[c]) best[c] = it.value(), fine[c] = static_cast<int>(i);
    }
  return fine;
}

// The case on the subdivided face (see the header comment).
fg::RetargetCase subdivide_case(const fg::RetargetCase& c, int levels) {
  const fg::SubdivisionOptions options{levels, fg::SubdivisionScheme::Automatic};
  const fg::SubdivisionOperator op = fg::make_subdivision_operator(c.target.neutral, options);
  auto refine_frames = [&](fg::Animation animation) {
    for (fg::Positions& frame : animation.frames) frame = op.S * frame;
    return animation;
  };
  fg::RetargetCase out;
  out.source_neutral = op.refine(c.source_neutral->V);
  out.source = refine_frames(c.source);
  out.target = fg::subdivide_rig(c.target, options);
  if (c.truth) out.truth = refine_frames(*c.truth);
  const std::vector<int> fine = fine_vertex_of_coarse(op.S);
  out.markers = c.markers;
  for (fg::Marker& m : out.markers.markers) {
    m.source_vertex = fine[static_cast<size_t>(m.source_vertex)];
    m.target_vertex = fine[static_cast<size_t>(m.target_vertex)];
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]).starts_with("-")) {
    std::fprintf(stderr, "usage: %s DIR [--frames N] [--subdivide LEVELS]\n", argv[0]);
    return 2;
  }
  int frames = 0, levels = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--frames") frames = std::atoi(argv[i + 1]);
    if (std::string(argv[i]) == "--subdivide") levels = std::atoi(argv[i + 1]);
  }
  if (!fg::testing::ict_data_available()) {
    std::printf("ICT data not found under %s: no case written\n", FACEGRAPH_DATA_DIR);
    return 0;
  }
  try {
    const fg::testing::IctCase ict = fg::testing::make_ict_case(frames);
    const fg::RetargetCase c = levels > 0 ? subdivide_case(ict.c, levels) : ict.c;
    fg::write_case(argv[1], c);
    std::printf("wrote %s: %d target vertices, %d shapes, %d frames\n", argv[1],
                c.target.num_vertices(), c.target.num_shapes(), c.source.num_frames());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_write_ict_case: %s\n", e.what());
    return 1;
  }
  return 0;
}
