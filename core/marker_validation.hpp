// Leave-markers-out validation of a growing marker basis: the markers are dealt into folds, and
// every fold keeps its own basis and its own solve without its markers. A candidate shape is
// judged by the error at each fold's held-out markers once that fold's own version of it (built
// without those markers) joins the fold's basis, so the validation sees how the shape is made,
// not only how well a finished shape fits (a shape built from every marker would judge itself).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rig_description.hpp"
#include "core/shape_weights.hpp"

namespace fg {

// Fold of each of #M markers: each region's markers (region_markers, marker indices) dealt in
// turn into `folds` groups, so that every fold holds some of every region; a marker in no region
// is in fold 0. Throws InputError if folds < 2.
std::vector<int> marker_folds(int markers, const std::vector<std::vector<int>>& region_markers,
                              int folds);

// The same split in spatial blocks: each region's markers ordered along the main axis of their
// positions (points #M×3) and cut into `folds` runs, so a held-out marker's neighbours are mostly
// held out with it. Throws InputError if folds < 2.
std::vector<int> blocked_marker_folds(const Eigen::MatrixXd& points,
                                      const std::vector<std::vector<int>>& region_markers,
                                      int folds);

class MarkerCrossValidation {
  struct Fold {
    Eigen::MatrixXd B;  // #3M×#K this fold's basis
    Eigen::MatrixXd W;  // #F×#K its solve without the fold's markers
    double error = 0;   // squared error at its held-out markers
  };

 public:
  // D #3M×#F marker data (dropped markers already filled); observed #M×#F, 1 where a marker has
  // data in a frame (its error counts), 0 where not; fold_of #M (marker_folds); B #3M×#K the
  // basis every fold starts from; relations #K its limits and relations.
  MarkerCrossValidation(Eigen::MatrixXd D, Eigen::MatrixXd observed, std::vector<int> fold_of,
                        const Eigen::MatrixXd& B, const ShapeRelations& relations,
                        const WeightSolveOptions& options);

  // One more shape tried in every fold: what add() keeps, so the folds are not solved again.
  class Trial {
   public:
    double error() const { return error_; }  // as error() would be with the shape

   private:
    friend class MarkerCrossValidation;
    std::vector<Fold> folds_;
    double error_ = 0;
  };

  int folds() const { return static_cast<int>(states_.size()); }
  bool held_out(int marker, int fold) const {
    return fold_of_[static_cast<size_t>(marker)] == fold;
  }
  // Squared error at the held-out markers, summed over folds, markers and frames.
  double error() const;
  // #3M: frame f's residual D − B·w of fold k's solve (at every marker; its held-out markers'
  // rows are what the fold was not fitted to).
  Eigen::VectorXd residual(int fold, int frame) const;
  // One more shape: columns #folds, each #3M, the shape's column in that fold's basis; relations
  // #K+1 for the wider basis. Throws InputError on a column count other than folds().
  Trial trial(const std::vector<Eigen::VectorXd>& columns, const ShapeRelations& relations) const;
  double error_with(const std::vector<Eigen::VectorXd>& columns,
                    const ShapeRelations& relations) const {
    return trial(columns, relations).error();
  }
  // Adds the shape of `tried` (a trial of this validation in its current state) for good.
  void add(Trial tried);

 private:
  Fold solved(Eigen::MatrixXd B, int fold, const ShapeRelations& relations) const;
  static Eigen::MatrixXd widened(const Eigen::MatrixXd& B, const Eigen::VectorXd& column);

  Eigen::MatrixXd D_, observed_;
  std::vector<int> fold_of_;
  WeightSolveOptions options_;
  std::vector<Fold> states_;
};

}  // namespace fg
