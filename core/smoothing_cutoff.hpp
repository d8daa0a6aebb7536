// Spacetime smoothing's cutoff chosen per shot by the markers of frames held out of the solve:
// for every candidate cutoff (0, frame by frame, first) the even frames are solved alone (a shot
// at half the frame rate, at that cutoff) and each odd frame's markers are predicted from the
// weights halfway between its neighbours, then the same with odd and even swapped; the squared
// error at the predicted markers scores the candidate. A held-out frame shares no per-frame noise
// with the frames solved, not even what a noisy head-motion fit adds to every marker of a frame
// alike, which held-out markers of the same frame would share (leave-markers-out folds, tried
// first, preferred no smoothing on the ICT capture at 0.5 mm, where the truth wants 4–6 Hz).
// Each candidate's solves start from the one before.
// The candidates run from less smoothing to more and stop once two in a row are worse than the
// best (more smoothing past its best only flattens more). The least smoothing whose error is
// within one standard error of the best wins (the one-standard-error rule of cross-validation):
// a cutoff is taken only where the held-out frames clearly prefer it, and a noise-free shot, where
// smoothing can only flatten real motion, keeps the frame-by-frame solve.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rig_description.hpp"
#include "core/shape_weights.hpp"

namespace fg {

struct SmoothingCutoffChoice {
  double hz = 0;  // the chosen cutoff (0: frame by frame)
  // The candidates tried, in order, and for each the squared error at the held-out frames'
  // markers (summed over markers and frames) and its standard error against the best's.
  std::vector<double> candidates_hz, held_out_error, standard_error;
};

// The cutoffs tried at frame rate fps: 0, then 16 Hz down to 2 Hz in steps of √2 (each a 4×
// stronger penalty than the one before), those below fps/4 (the Nyquist frequency of the
// half-rate shots the candidates are solved on).
std::vector<double> smoothing_cutoff_ladder(double fps);

// B #3M×#K marker basis (xyz rows per marker), D #3M×#F marker deltas (dropped markers already
// filled), observed #M×#F (1 where a marker has data in a frame, so its error counts; 0 where
// not), relations #K. `options` is the solve the cutoff is for (its smoothing_hz and smoothing
// are ignored; fps its frame rate). The standard error of the difference between two candidates
// comes from cells of about one second of one parity's frames, taken as independent. Shots of
// fewer than 6 frames, or without a frame rate, get 0. Throws InputError on mismatched sizes.
SmoothingCutoffChoice choose_smoothing_cutoff(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                              const Eigen::MatrixXd& observed,
                                              const WeightSolveOptions& options,
                                              const ShapeRelations& relations);

}  // namespace fg
