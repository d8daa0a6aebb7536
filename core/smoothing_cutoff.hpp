// Spacetime smoothing's cutoff chosen per shot by leave-markers-out validation: every candidate
// cutoff (0, frame by frame, first) solves each fold of the markers without that fold's markers,
// and is scored by the squared error at them. The candidates run from less smoothing to more, and
// stop once the error has risen past the best for two candidates in a row (more smoothing past
// its best only flattens more). The least smoothing whose error is within one standard error of
// the best wins (the one-standard-error rule of cross-validation): a cutoff is taken only where
// the held-out markers clearly prefer it, and noise-free data, where smoothing can only flatten
// real motion, keeps the frame-by-frame solve.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rig_description.hpp"
#include "core/shape_weights.hpp"

namespace fg {

struct SmoothingCutoffChoice {
  double hz = 0;  // the chosen cutoff (0: frame by frame)
  // The candidates tried, in order, and for each the squared error at the held-out markers
  // (summed over folds, markers and frames) and its standard error against the best candidate's.
  std::vector<double> candidates_hz, held_out_error, standard_error;
};

// The cutoffs tried at frame rate fps: 0, then 16 Hz down to 2 Hz in steps of √2 (each a 4×
// stronger penalty than the one before), those below the Nyquist frequency fps/2.
std::vector<double> smoothing_cutoff_ladder(double fps);

// B #3M×#K marker basis (xyz rows per marker), D #3M×#F marker deltas (dropped markers already
// filled), observed #M×#F (1 where a marker has data in a frame, so its error counts; 0 where
// not), fold_of #M (marker_folds; ≥ 2 folds), relations #K. `options` is the solve the cutoff is
// for (its smoothing_hz and smoothing are ignored; fps must be > 0). The standard error of the
// difference between two candidates comes from cells of one fold over about one second of frames.
// Throws InputError on mismatched sizes.
SmoothingCutoffChoice choose_smoothing_cutoff(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                              const Eigen::MatrixXd& observed,
                                              const std::vector<int>& fold_of,
                                              const WeightSolveOptions& options,
                                              const ShapeRelations& relations);

}  // namespace fg
