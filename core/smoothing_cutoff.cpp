#include "core/smoothing_cutoff.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/solve_without_markers.hpp"

namespace fg {
namespace {

// What every candidate is scored on: the folds' held-out markers and the (fold, block) cells.
struct Folds {
  std::vector<std::vector<int>> held_out;  // per fold, its marker indices
  Eigen::Index block_frames = 1;           // frames per cell (about one second)
  Eigen::Index blocks = 1;                 // cells per fold
};

Folds folds_of(const std::vector<int>& fold_of, Eigen::Index frames, double fps) {
  Folds f;
  int count = 0;
  for (int k : fold_of) count = std::max(count, k + 1);
  f.held_out.resize(static_cast<size_t>(count));
  for (size_t mk = 0; mk < fold_of.size(); ++mk)
    f.held_out[static_cast<size_t>(fold_of[mk])].push_back(static_cast<int>(mk));
  f.block_frames = std::max<Eigen::Index>(1, std::lround(fps));
  f.blocks = (frames + f.block_frames - 1) / f.block_frames;
  return f;
}

// #folds·#blocks squared errors at the held-out markers of the solve at cutoff `hz`, per fold and
// block of frames.
Eigen::VectorXd cell_errors(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                            const Eigen::MatrixXd& observed, const Folds& folds,
                            WeightSolveOptions o, const ShapeRelations& relations, double hz) {
  o.smoothing = 0;
  o.smoothing_hz = hz;
  const Eigen::Index blocks = folds.blocks;
  Eigen::VectorXd cells =
      Eigen::VectorXd::Zero(static_cast<Eigen::Index>(folds.held_out.size()) * blocks);
  tbb::parallel_for(size_t{0}, folds.held_out.size(), [&](size_t k) {
    const std::vector<int>& held = folds.held_out[k];
    if (held.empty()) return;
    const Eigen::MatrixXd E = D - B * solve_without_markers(B, D, held, o, relations).transpose();
    for (Eigen::Index f = 0; f < D.cols(); ++f) {
      double sum = 0;
      for (int mk : held) sum += E.block(3 * mk, f, 3, 1).squaredNorm() * observed(mk, f);
      cells[static_cast<Eigen::Index>(k) * blocks + f / folds.block_frames] += sum;
    }
  });
  return cells;
}

// The standard error of the summed difference between two candidates' cells (#cells each),
// taking the cells as independent.
double standard_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = a.size();
  if (n < 2) return 0;
  const Eigen::VectorXd d = a - b;
  const double variance = (d.array() - d.mean()).square().sum() / double(n - 1);
  return std::sqrt(double(n) * variance);
}

}  // namespace

std::vector<double> smoothing_cutoff_ladder(double fps) {
  std::vector<double> ladder = {0};
  for (int step = 0; step <= 6; ++step) {
    const double hz = 16 / std::pow(std::sqrt(2.0), step);
    if (hz < fps / 2) ladder.push_back(hz);
  }
  return ladder;
}

SmoothingCutoffChoice choose_smoothing_cutoff(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                              const Eigen::MatrixXd& observed,
                                              const std::vector<int>& fold_of,
                                              const WeightSolveOptions& options,
                                              const ShapeRelations& relations) {
  const Eigen::Index M = static_cast<Eigen::Index>(fold_of.size());
  if (B.rows() != 3 * M || D.rows() != 3 * M || observed.rows() != M || observed.cols() != D.cols())
    throw InputError("smoothing cutoff: " + std::to_string(M) + " markers, basis " +
                     std::to_string(B.rows()) + " rows, data " + std::to_string(D.rows()) + "×" +
                     std::to_string(D.cols()) + ", mask " + std::to_string(observed.rows()) + "×" +
                     std::to_string(observed.cols()));
  SmoothingCutoffChoice choice;
  if (D.cols() < 3 || !(options.fps > 0)) return choice;  // nothing a second difference can see
  const Folds folds = folds_of(fold_of, D.cols(), options.fps);
  std::vector<Eigen::VectorXd> cells;
  size_t best = 0;
  for (double hz : smoothing_cutoff_ladder(options.fps)) {
    cells.push_back(cell_errors(B, D, observed, folds, options, relations, hz));
    choice.candidates_hz.push_back(hz);
    choice.held_out_error.push_back(cells.back().sum());
    const size_t i = cells.size() - 1;
    if (choice.held_out_error[i] < choice.held_out_error[best]) best = i;
    if (i >= best + 2) break;  // two candidates in a row worse than the best
  }
  // The least smoothing (the first candidate) within one standard error of the best.
  for (size_t i = 0; i < cells.size(); ++i)
    choice.standard_error.push_back(standard_error(cells[i], cells[best]));
  for (size_t i = 0; i <= best; ++i)
    if (choice.held_out_error[i] - choice.held_out_error[best] <= choice.standard_error[i]) {
      choice.hz = choice.candidates_hz[i];
      break;
    }
  return choice;
}

}  // namespace fg
