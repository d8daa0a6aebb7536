// sample.json: what the generator made and how (a record for tests, benchmarks and people).
#pragma once

#include <string>

#include "samples/sample_case.hpp"

namespace fg::samples {

// Weights at or above this count as a peak of a missing shape in the manifest and summaries.
inline constexpr double kMissingPeakWeight = 0.5;

// The manifest as JSON text:
//   {"format_version": 1, "generator": "facegraph sample", "seed", "frames", "fps", "jitter",
//    "grid": {"columns", "rows", "vertices", "faces"},
//    "source": {"proportions": {...}, "shapes": [...]}, "target": {...},
//    "missing_shapes": [{"name", "peaks": [{"frame", "weight"}], "frames_used": [...]}],
//    "source_weights": {"shapes": [...], "frames": [...], "weights": [[...], ...]},
//    "markers": {"upper": 24, "lower": 30}}
std::string sample_manifest_json(const SampleCase& sample);

}  // namespace fg::samples
