#include "core/smoothing_cutoff.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace fg {
namespace {

// #2·#blocks squared errors at the markers of the held-out frames, per parity and block of about
// one second: the frames of one parity solved alone (a shot at half the frame rate, at cutoff
// `hz`), each frame of the other predicted halfway between its solved neighbours. solved[parity]
// (#frames of that parity×#K) holds the previous candidate's weights, where this one's solve
// starts (empty: from the per-frame weights), and is left holding this one's.
Eigen::VectorXd cell_errors(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                            const Eigen::MatrixXd& observed, WeightSolveOptions o,
                            const ShapeRelations& relations, double hz,
                            std::array<Eigen::MatrixXd, 2>& solved_weights) {
  const double fps = o.fps;
  o.smoothing = 0;
  o.smoothing_hz = hz;
  o.fps = fps / 2;
  const Eigen::Index F = D.cols();
  const Eigen::Index block = std::max<Eigen::Index>(1, std::lround(fps));
  const Eigen::Index blocks = (F + block - 1) / block;
  Eigen::VectorXd cells = Eigen::VectorXd::Zero(2 * blocks);
  tbb::parallel_for(0, 2, [&](int parity) {
    const Eigen::Index solved = (F - parity + 1) / 2;  // frames parity, parity + 2, ...
    Eigen::MatrixXd Ds(D.rows(), solved);
    for (Eigen::Index i = 0; i < solved; ++i) Ds.col(i) = D.col(parity + 2 * i);
    Eigen::MatrixXd& W = solved_weights[static_cast<size_t>(parity)];  // #solved×#K
    W = solve_shape_weights(B, Ds, o, relations, nullptr, W.size() ? &W : nullptr);
    for (Eigen::Index f = 1 - parity; f < F; f += 2) {
      const Eigen::Index before = (f - parity) / 2, after = before + 1;  // the neighbours
      const Eigen::VectorXd w = after < solved && f > 0
                                    ? Eigen::VectorXd(0.5 * (W.row(before) + W.row(after)))
                                    : Eigen::VectorXd(W.row(f > 0 ? before : 0));
      const Eigen::VectorXd e = D.col(f) - B * w;
      double sum = 0;
      for (Eigen::Index m = 0; m < observed.rows(); ++m)
        sum += e.segment<3>(3 * m).squaredNorm() * observed(m, f);
      cells[parity * blocks + f / block] += sum;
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
    if (hz < fps / 4) ladder.push_back(hz);
  }
  return ladder;
}

SmoothingCutoffChoice choose_smoothing_cutoff(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                              const Eigen::MatrixXd& observed,
                                              const WeightSolveOptions& options,
                                              const ShapeRelations& relations) {
  const Eigen::Index M = observed.rows();
  if (B.rows() != 3 * M || D.rows() != 3 * M || observed.cols() != D.cols())
    throw InputError("smoothing cutoff: basis " + std::to_string(B.rows()) + " rows, data " +
                     std::to_string(D.rows()) + "×" + std::to_string(D.cols()) + ", mask " +
                     std::to_string(observed.rows()) + "×" + std::to_string(observed.cols()));
  SmoothingCutoffChoice choice;
  if (D.cols() < 6 || !(options.fps > 0)) return choice;  // too short to hold frames out
  std::vector<Eigen::VectorXd> cells;
  std::array<Eigen::MatrixXd, 2> solved;  // each candidate starts from the one before
  size_t best = 0;
  for (double hz : smoothing_cutoff_ladder(options.fps)) {
    cells.push_back(cell_errors(B, D, observed, options, relations, hz, solved));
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
