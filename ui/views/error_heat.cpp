#include "ui/views/error_heat.hpp"

#include <algorithm>
#include <numeric>

#include "core/error.hpp"
#include "core/marker_basis.hpp"
#include "core/region_assignment.hpp"
#include "core/rig_description.hpp"
#include "core/weights.hpp"

namespace fg::ui {

std::shared_ptr<ErrorHeat> ErrorHeat::make(ErrorHeatInputs in) {
  if (!in.report || !in.match || !in.target || !in.deformed || !in.base_weights || !in.weights)
    return nullptr;
  std::shared_ptr<ErrorHeat> heat(new ErrorHeat);
  ErrorHeat& h = *heat;
  const ProportionMatch& match = *in.match;
  const Rig& target = *in.target;
  h.num_frames_ = static_cast<int>(in.report->result.frames.size());
  try {
    h.W_base_ = weights_in_rig_order(*in.base_weights, target, "base_weights");
    h.W_final_ = weights_in_rig_order(*in.weights, target, "weights");
    if (h.num_frames_ == 0 || h.W_base_.rows() != h.num_frames_ ||
        h.W_final_.rows() != h.num_frames_ || in.deformed->num_shapes() != target.num_shapes())
      return nullptr;
    if (in.truth && in.truth->num_frames() == 0) in.truth = nullptr;  // empty: none
    if (in.truth || (in.truth_frames && in.truth_frames->num_frames() != h.num_frames_))
      in.truth_frames = nullptr;  // a resident truth first
    // A truth read frame by frame: its first frame read once, for its vertex count.
    if (in.truth
            ? in.truth->num_frames() == h.num_frames_ &&
                  in.truth->points_per_frame() == target.num_vertices()
            : in.truth_frames && in.truth_frames->read_frame(0).rows() == target.num_vertices()) {
      h.kind_ = ErrorFieldKind::Truth;
    } else if (match.source->kind == Animation::Kind::FullMesh &&
               (match.source_neutral ||
                match.source->points_per_frame() == target.num_vertices())) {
      h.kind_ = ErrorFieldKind::SourceDelta;
      h.dense_ = std::make_unique<DenseSource>(dense_source(match, target, *in.deformed));
    } else {
      h.kind_ = ErrorFieldKind::HeldOutMarkers;
      // The held-out solves smooth as the final weights were solved (as Error Report's own).
      RetargetOptions o = in.report->options;
      o.smoothing_hz = in.weights->smoothing_hz;
      const Rig& deformed = *in.deformed;
      const auto shape_regions = assign_shapes_to_regions(deformed, match.marker_vertices,
                                                          match.regions, o.shared_region_fraction);
      const Eigen::MatrixXd B =
          marker_basis(deformed, match.marker_vertices, match.regions, shape_regions);
      // As the report's own held-out figures (attach_held_out_errors), per marker.
      const int base_shapes = in.base_weights->num_shapes();
      if (base_shapes > deformed.num_shapes()) return nullptr;
      const WeightSolveOptions solve = weight_solve_options(o, match);
      const std::vector<std::string> base_names(deformed.shape_names.begin(),
                                                deformed.shape_names.begin() + base_shapes);
      h.held_base_ =
          held_out_marker_distances(match, B.leftCols(base_shapes), solve,
                                    resolve_shape_relations(deformed.description, base_names));
      h.held_final_ =
          base_shapes == deformed.num_shapes()
              ? h.held_base_
              : held_out_marker_distances(
                    match, B, solve,
                    resolve_shape_relations(deformed.description, deformed.shape_names));
      h.spread_ = std::make_unique<HarmonicSpread>(target.neutral.V, target.neutral.triangulate(),
                                                   match.marker_vertices);
    }
  } catch (const InputError&) {
    return nullptr;  // values from another graph, or a source the dense fit cannot read
  }
  h.in_ = std::move(in);
  int worst = 0;
  for (int f = 1; f < h.num_frames_; ++f)
    if (h.frame_error(f, false) > h.frame_error(worst, false)) worst = f;
  // The 99th percentile, not the maximum: one stray vertex should not turn the face dark.
  Eigen::VectorXd e = h.field(worst, false);
  const Eigen::Index at =
      std::min<Eigen::Index>(e.size() - 1, Eigen::Index(0.99 * double(e.size())));
  std::nth_element(e.data(), e.data() + at, e.data() + e.size());
  h.scale_ = e.size() ? e(at) : 0.0;
  if (!(h.scale_ > 0)) h.scale_ = 1;
  return heat;
}

int ErrorHeat::num_vertices() const {
  return in_.target->num_vertices();
}

Eigen::MatrixXd ErrorHeat::weights_row(int f, bool supplemental) const {
  return (supplemental ? W_final_ : W_base_).row(f).transpose();
}

Eigen::VectorXd ErrorHeat::field(int frame, bool supplemental) const {
  const int f = std::clamp(frame, 0, num_frames_ - 1);
  switch (kind_) {
    case ErrorFieldKind::Truth:
      return vertex_distances(
          in_.target->evaluate(weights_row(f, supplemental)),
          in_.truth ? in_.truth->frames[static_cast<size_t>(f)] : in_.truth_frames->read_frame(f));
    case ErrorFieldKind::SourceDelta:
      return source_delta_errors(*dense_, *in_.deformed, weights_row(f, supplemental), f);
    case ErrorFieldKind::HeldOutMarkers:
      return spread_->apply((supplemental ? held_final_ : held_base_).col(f));
  }
  return {};
}

double ErrorHeat::frame_error(int frame, bool supplemental) const {
  const int f = std::clamp(frame, 0, num_frames_ - 1);
  const FrameReport& fr = in_.report->result.frames[static_cast<size_t>(f)];
  if (kind_ == ErrorFieldKind::Truth && fr.surface_base && fr.surface_final)
    return (supplemental ? fr.surface_final : fr.surface_base)->rms;
  if (kind_ == ErrorFieldKind::HeldOutMarkers)
    return supplemental ? fr.held_out_final : fr.held_out_base;
  const auto key = std::make_pair(f, supplemental);
  if (auto it = frame_error_cache_.find(key); it != frame_error_cache_.end()) return it->second;
  const Eigen::VectorXd e = field(f, supplemental);
  const double rms = e.size() ? std::sqrt(e.squaredNorm() / double(e.size())) : 0.0;
  return frame_error_cache_[key] = rms;
}

std::vector<int> ErrorHeat::worst_frames(int n) const {
  std::vector<int> order(static_cast<size_t>(num_frames_));
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> error(order.size());
  for (int f : order) error[static_cast<size_t>(f)] = frame_error(f, true);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return error[static_cast<size_t>(a)] > error[static_cast<size_t>(b)];
  });
  order.resize(std::min<size_t>(order.size(), static_cast<size_t>(std::max(n, 0))));
  return order;
}

std::vector<std::pair<std::string, double>> ErrorHeat::region_errors(int frame) const {
  const Eigen::VectorXd e = field(frame, true);
  const Regions& regions = in_.match->vertex_regions;
  std::vector<double> sum(regions.names.size(), 0.0), count(regions.names.size(), 0.0);
  for (size_t v = 0; v < regions.vertex_region.size() && Eigen::Index(v) < e.size(); ++v)
    if (const int r = regions.vertex_region[v]; r >= 0 && size_t(r) < sum.size()) {
      sum[size_t(r)] += e(Eigen::Index(v)) * e(Eigen::Index(v));
      count[size_t(r)] += 1;
    }
  std::vector<std::pair<std::string, double>> out;
  for (size_t r = 0; r < sum.size(); ++r)
    if (count[r] > 0) out.emplace_back(regions.names[r], std::sqrt(sum[r] / count[r]));
  return out;
}

}  // namespace fg::ui
