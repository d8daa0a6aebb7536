// The procedural sample case: a source and a target character with different proportions, the
// source rig (19 shapes) and the target rig (14: it lacks 5), a seeded source performance, the
// paper's 24 + 30 markers, upper/lower regions and the ground-truth target frames — everything
// deterministic from the seed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/animation.hpp"
#include "core/markers.hpp"
#include "core/retarget_case.hpp"
#include "core/rig.hpp"
#include "core/weights.hpp"
#include "samples/face_character.hpp"
#include "samples/face_grid.hpp"
#include "samples/face_layout.hpp"

namespace fg::samples {

struct SampleOptions {
  std::uint64_t seed = 1;
  int frames = 100;      // source animation length (≥ 1)
  double jitter = 0.04;  // each proportion varies by up to ±jitter with the seed (0: fixed faces)
  double fps = 30.0;
};

struct SampleCase {
  SampleOptions options;
  FaceLayout layout;
  FaceGrid grid;  // the shared canonical topology
  FaceProportions source_proportions, target_proportions;

  Rig source_rig;        // all 19 expressions, regions set
  Rig target_rig;        // the 14 the target has, regions set (what a retargeter is given)
  Rig target_truth_rig;  // the target's own version of all 19 (the ground truth)
  std::vector<std::string> missing_shapes;  // in the source rig, not in the target rig

  Weights source_weights;  // #F×19: the performance, columns in source_rig order
  Animation source;        // FullMesh: source_rig evaluated at source_weights
  Animation truth;         // FullMesh: target_truth_rig evaluated at source_weights
  MarkerSet markers;       // 24 upper + 30 lower, source_vertex == target_vertex

  // The case as the loaders see it (source neutral, animation, target rig, markers, truth).
  RetargetCase to_retarget_case() const;
};

// Throws InputError on frames < 1, jitter outside [0, 0.2) or fps ≤ 0.
SampleCase make_sample_case(const SampleOptions& options);

// What write_sample_case wrote, for summaries.
struct SampleCaseFiles {
  std::filesystem::path dir, source_neutral, source_frames, target_neutral, target_shapes, regions,
      markers, truth_frames, truth_weights, truth_shapes, manifest;
};

// Writes the case layout of docs/design.md ("Files of a retargeting case") through fg::write_case,
// plus truth/weights.csv (the source weights), truth/shapes/NAME.obj (the target's true version of
// each missing shape) and sample.json (generator options, proportions, shapes, missing shapes
// with the frames where they peak, per-frame weights). Every file is written atomically.
// An existing folder must be empty or hold an earlier sample case (its source/, target/ and
// truth/ are then replaced). Throws InputError naming the path if the folder holds other files or
// cannot be written.
SampleCaseFiles write_sample_case(const std::filesystem::path& dir, const SampleCase& sample);

}  // namespace fg::samples
