#include "core/limit_marker_error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace fg {

Eigen::MatrixXd limit_marker_error(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                   const Eigen::MatrixXd& W_anchor, const Eigen::MatrixXd& W_fit,
                                   double slack) {
  if (!(slack >= 0)) throw InputError("limit_marker_error: slack must be ≥ 0");
  if (D.rows() != B.rows() || W_anchor.rows() != D.cols() || W_fit.rows() != D.cols() ||
      W_anchor.cols() != B.cols() || W_fit.cols() != B.cols())
    throw InputError("limit_marker_error: B " + std::to_string(B.rows()) + "×" +
                     std::to_string(B.cols()) + ", D " + std::to_string(D.rows()) + "×" +
                     std::to_string(D.cols()) + ", weights " + std::to_string(W_anchor.rows()) +
                     "×" + std::to_string(W_anchor.cols()) + " and " +
                     std::to_string(W_fit.rows()) + "×" + std::to_string(W_fit.cols()));
  Eigen::MatrixXd W = W_fit;
  const double grow = (1 + slack) * (1 + slack) - 1;  // allowed ‖r‖² increase over ‖r0‖²
  for (Eigen::Index f = 0; f < D.cols(); ++f) {
    const Eigen::VectorXd step = (W_fit.row(f) - W_anchor.row(f)).transpose();
    const Eigen::VectorXd r0 = D.col(f) - B * W_anchor.row(f).transpose();
    const Eigen::VectorXd delta = B * step;  // r(t) = r0 − t·delta
    // ‖r(t)‖² − (1+s)²‖r0‖² = a t² − 2 b t − c, with c ≥ 0: ≤ 0 on [0, t*].
    const double a = delta.squaredNorm(), b = r0.dot(delta), c = grow * r0.squaredNorm();
    if (a - 2 * b - c <= 0) continue;  // the fit itself is within the limit
    const double t = (b + std::sqrt(std::max(0.0, b * b + a * c))) / a;
    W.row(f) = W_anchor.row(f) + std::clamp(t, 0.0, 1.0) * step.transpose();
  }
  return W;
}

}  // namespace fg
