// The error heat map the inspector paints on the target for an Error Report: per frame and
// target vertex, the error of the base result or the supplemental one (A/B), from the best
// evidence there is (core/error_field.hpp): the truth; else the warped source delta of a
// full-mesh source; else the held-out marker error, spread over the face. Both results share one
// colour scale, so A/B compares like with like. Qt- and GL-free, so it is unit-tested.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/error_field.hpp"
#include "core/harmonic_spread.hpp"
#include "core/io/animation.hpp"
#include "nodes/face_values.hpp"

namespace fg::ui {

struct ErrorHeatInputs {
  std::shared_ptr<const nodes::RetargetReport> report;
  std::shared_ptr<const ProportionMatch> match;
  std::shared_ptr<const Rig> target, deformed;  // the final (augmented) rig and its warped twin
  std::shared_ptr<const Weights> base_weights, weights;
  std::shared_ptr<const Animation> truth;  // null or empty: none
  // ... or the truth read frame by frame (Open Sequence), when `truth` is none
  std::shared_ptr<const ObjSequence> truth_frames;
};

class ErrorHeat {
 public:
  // Null when the inputs cannot give a field (a missing value, counts that do not agree).
  static std::shared_ptr<ErrorHeat> make(ErrorHeatInputs inputs);

  ErrorFieldKind kind() const { return kind_; }
  int num_frames() const { return num_frames_; }
  int num_vertices() const;
  // #V target errors at frame f (clamped), of the supplemental result or the base one.
  Eigen::VectorXd field(int frame, bool supplemental) const;
  // The colour scale's top, shared by both results: the 99th percentile of the base errors at
  // the frame whose base error is worst (frame_error); errors above it show as the top colour.
  double scale() const { return scale_; }
  // The frame's one-number error (RMS over the vertices, or the report's held-out RMS).
  double frame_error(int frame, bool supplemental) const;
  // Frame indices, worst supplemental error first; at most n.
  std::vector<int> worst_frames(int n) const;
  // Per region (name, RMS of the supplemental field over its vertices) at frame f.
  std::vector<std::pair<std::string, double>> region_errors(int frame) const;

 private:
  ErrorHeat() = default;
  Eigen::MatrixXd weights_row(int frame, bool supplemental) const;

  ErrorHeatInputs in_;
  ErrorFieldKind kind_ = ErrorFieldKind::Truth;
  int num_frames_ = 0;
  double scale_ = 0;
  Eigen::MatrixXd W_base_, W_final_;  // #F×#K in the target's shape order
  std::unique_ptr<DenseSource> dense_;
  std::unique_ptr<HarmonicSpread> spread_;
  Eigen::MatrixXd held_base_, held_final_;  // #M×#F held-out distances
  mutable std::map<std::pair<int, bool>, double> frame_error_cache_;
};

}  // namespace fg::ui
