#include "core/error_field.hpp"

#include <string>
#include <vector>

#include "core/error.hpp"

namespace fg {

const char* describe(ErrorFieldKind kind) {
  switch (kind) {
    case ErrorFieldKind::Truth:
      return "distance to the truth";
    case ErrorFieldKind::SourceDelta:
      return "distance to the warped source delta";
    case ErrorFieldKind::HeldOutMarkers:
      return "held-out marker error, spread over the face";
  }
  return "?";
}

Eigen::VectorXd vertex_distances(const Positions& A, const Positions& B) {
  if (A.rows() != B.rows())
    throw InputError("vertex distances: " + std::to_string(A.rows()) + " and " +
                     std::to_string(B.rows()) + " vertices");
  return (A - B).rowwise().norm();
}

Eigen::VectorXd source_delta_errors(const DenseSource& dense, const Rig& deformed,
                                    const Eigen::VectorXd& w, int frame) {
  const Eigen::Index V = deformed.num_vertices();
  if (dense.rows() != 3 * V || frame < 0 || frame >= dense.num_frames())
    throw InputError("source delta errors: frame " + std::to_string(frame) + " or " +
                     std::to_string(V) + " vertices do not match the dense source");
  const Positions delta = deformed.evaluate(w) - deformed.neutral.V;
  return (delta - dense.delta(frame)).rowwise().norm();
}

}  // namespace fg
