#include "samples/face_animation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "samples/sample_random.hpp"

namespace fg::samples {

namespace {

struct Event {
  int center = 0;      // frame index of the peak
  int half_width = 1;  // frames from the peak to where the curve is back at 0
  double peak = 0.0;
};

bool overlaps(const Event& a, const Event& b) {
  return std::abs(a.center - b.center) < a.half_width + b.half_width;
}

}  // namespace

Weights make_sample_weights(const std::vector<SampleExpression>& expressions, int frames,
                            std::uint64_t seed) {
  if (frames < 1)
    throw InputError("sample animation: frames must be at least 1 (got " + std::to_string(frames) +
                     ")");
  SampleRandom random(seed ^ 0xA11CE5EEDull);
  Weights weights;
  weights.W = Eigen::MatrixXd::Zero(frames, static_cast<Eigen::Index>(expressions.size()));
  for (int f = 0; f < frames; ++f) weights.frame_numbers.push_back(f + 1);
  const int max_half_width = std::max(2, frames / 4);

  for (size_t k = 0; k < expressions.size(); ++k) {
    weights.shape_names.push_back(expressions[k].name);
    const bool missing = !expressions[k].in_target_rig;
    const int wanted = random.integer(1, 2);
    std::vector<Event> events;
    // Events of one expression never overlap, so their sum stays within [0, 1] without clamping.
    for (int attempt = 0; attempt < 50 && static_cast<int>(events.size()) < wanted; ++attempt) {
      Event e;
      e.center = random.integer(0, frames - 1);
      e.half_width = std::min(max_half_width, random.integer(5, 14));
      e.peak = missing ? random.uniform(0.8, 1.0) : random.uniform(0.35, 1.0);
      if (std::none_of(events.begin(), events.end(),
                       [&](const Event& other) { return overlaps(e, other); }))
        events.push_back(e);
    }
    for (const Event& e : events) {
      for (int f = std::max(0, e.center - e.half_width + 1);
           f <= std::min(frames - 1, e.center + e.half_width - 1); ++f) {
        const double phase = std::numbers::pi * (f - e.center) / e.half_width;
        weights.W(f, static_cast<Eigen::Index>(k)) += e.peak * 0.5 * (1.0 + std::cos(phase));
      }
    }
  }
  return weights;
}

std::vector<WeightPeak> weight_peaks(const Weights& weights, int shape, double min_weight) {
  if (shape < 0 || shape >= weights.num_shapes()) {
    throw InputError("weight_peaks: shape " + std::to_string(shape) + " out of range (there are " +
                     std::to_string(weights.num_shapes()) + ")");
  }
  std::vector<WeightPeak> peaks;
  const Eigen::VectorXd w = weights.W.col(shape);
  for (Eigen::Index f = 0; f < w.size(); ++f) {
    const bool rises = f == 0 || w[f] >= w[f - 1];
    const bool falls = f + 1 == w.size() || w[f] > w[f + 1];
    if (rises && falls && w[f] >= min_weight)
      peaks.push_back({weights.frame_numbers[static_cast<size_t>(f)], w[f]});
  }
  return peaks;
}

}  // namespace fg::samples
