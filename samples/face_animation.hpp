// The source performance of the sample case: smooth blendshape weight curves, seeded.
#pragma once

#include <cstdint>
#include <vector>

#include "core/weights.hpp"
#include "samples/face_expressions.hpp"

namespace fg::samples {

// #frames × #expressions weights in [0, 1], frame numbers 1..frames. Every expression performs
// one or two separate raised-cosine events (peak 0.35–1.0, 5–14 frames each side); the
// expressions the target lacks each peak at 0.8–1.0 at least once, so some frames really need
// them. Throws InputError if frames < 1.
Weights make_sample_weights(const std::vector<SampleExpression>& expressions, int frames,
                            std::uint64_t seed);

struct WeightPeak {
  int frame = 0;        // frame number
  double weight = 0.0;  // weight there
};

// The local maxima of column `shape` of `weights` that reach at least `min_weight`. Throws
// InputError if `shape` is out of range.
std::vector<WeightPeak> weight_peaks(const Weights& weights, int shape, double min_weight);

}  // namespace fg::samples
