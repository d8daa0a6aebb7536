#include "core/rigid_fit.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace fg {

Positions RigidTransform::apply(const Positions& P) const {
  return ((scale * P) * rotation.transpose()).rowwise() + translation;
}

RigidTransform RigidTransform::inverse() const {
  RigidTransform inv;
  inv.rotation = rotation.transpose();
  inv.scale = 1.0 / scale;
  inv.translation = -inv.scale * translation * rotation;  // −(1/s) Rᵀ t, as a row
  return inv;
}

RigidTransform fit_rigid(const Positions& from, const Positions& to,
                         const RigidFitOptions& options) {
  const Eigen::Index N = from.rows();
  if (to.rows() != N) {
    throw InputError("fit_rigid: " + std::to_string(N) + " source points but " +
                     std::to_string(to.rows()) + " target points");
  }
  if (N < 3) {
    throw InputError("fit_rigid: a rigid fit needs at least 3 points, got " + std::to_string(N));
  }
  if (!from.allFinite() || !to.allFinite())
    throw InputError("fit_rigid: a point has a non-finite coordinate");

  const Eigen::RowVector3d from_centroid = from.colwise().mean();
  const Eigen::RowVector3d to_centroid = to.colwise().mean();
  const Eigen::MatrixXd X = from.rowwise() - from_centroid;  // #N×3
  const Eigen::MatrixXd Y = to.rowwise() - to_centroid;      // #N×3

  // The rotation is determined only if the source points span at least a plane.
  const Eigen::JacobiSVD<Eigen::MatrixXd> spread(X);
  const Eigen::Vector3d sigma = spread.singularValues();
  if (!(sigma(0) > 0.0) || sigma(1) < 1e-9 * sigma(0)) {
    std::ostringstream msg;
    msg << "fit_rigid: the " << N << " source points are "
        << (sigma(0) > 0.0 ? "collinear" : "coincident") << " (spread " << sigma(0) << " along "
        << "the first axis, " << sigma(1) << " across it): the rotation is undetermined";
    throw InputError(msg.str());
  }

  const Eigen::Matrix3d cross = X.transpose() * Y;  // Σ x_i y_iᵀ
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  // Reflection guard: flip the weakest axis so that det(R) = +1.
  Eigen::Vector3d flip(1.0, 1.0, (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0);

  RigidTransform T;
  T.rotation = V * flip.asDiagonal() * U.transpose();
  if (options.allow_scale) {
    T.scale = svd.singularValues().dot(flip) / X.squaredNorm();
    if (!(T.scale > 0.0)) {
      throw InputError("fit_rigid: the target points do not determine a positive scale");
    }
  }
  T.translation = to_centroid - T.scale * from_centroid * T.rotation.transpose();
  return T;
}

std::vector<Positions> remove_rigid_motion(const std::vector<Positions>& frames,
                                           const Positions& reference,
                                           const std::vector<int>& stable,
                                           const RigidFitOptions& options,
                                           const std::vector<std::vector<int>>& left_out) {
  for (int row : stable) {
    if (row < 0 || row >= reference.rows()) {
      throw InputError("remove_rigid_motion: stable marker row " + std::to_string(row) +
                       " is out of range (the reference has " + std::to_string(reference.rows()) +
                       " rows)");
    }
  }
  if (!left_out.empty() && left_out.size() != frames.size())
    throw InputError("remove_rigid_motion: rows left out for " + std::to_string(left_out.size()) +
                     " frames, there are " + std::to_string(frames.size()));
  std::vector<Positions> out;
  out.reserve(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    const Positions& frame = frames[f];
    if (frame.rows() != reference.rows()) {
      throw InputError("remove_rigid_motion: frame " + std::to_string(f) + " has " +
                       std::to_string(frame.rows()) + " rows but the reference has " +
                       std::to_string(reference.rows()));
    }
    std::vector<int> rows;
    for (int row : stable)
      if (left_out.empty() ||
          std::find(left_out[f].begin(), left_out[f].end(), row) == left_out[f].end())
        rows.push_back(row);
    Positions frame_stable(static_cast<Eigen::Index>(rows.size()), 3);
    Positions reference_stable(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t i = 0; i < rows.size(); ++i) {
      frame_stable.row(static_cast<Eigen::Index>(i)) = frame.row(rows[i]);
      reference_stable.row(static_cast<Eigen::Index>(i)) = reference.row(rows[i]);
    }
    try {
      out.push_back(fit_rigid(frame_stable, reference_stable, options).apply(frame));
    } catch (const InputError& e) {
      throw InputError("remove_rigid_motion: frame " + std::to_string(f) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace fg
