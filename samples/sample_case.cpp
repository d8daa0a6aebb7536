#include "samples/sample_case.hpp"

#include <cmath>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/obj.hpp"
#include "core/io/retarget_case.hpp"
#include "core/io/weights.hpp"
#include "samples/face_animation.hpp"
#include "samples/face_expressions.hpp"
#include "samples/face_markers.hpp"
#include "samples/sample_manifest.hpp"

namespace fg::samples {

namespace {

// The rig of `character` over the grid with every sample expression.
Rig build_rig(const FaceCharacter& character, const FaceGrid& grid, const Regions& regions,
              const std::string& context) {
  Rig rig;
  rig.neutral = with_positions(grid.topology, character.neutral(grid));
  rig.regions = regions;
  const auto& expressions = sample_expressions();
  for (size_t k = 0; k < expressions.size(); ++k) {
    rig.add_shape_positions(
        expressions[k].name,
        expression_positions(character, grid, rig.neutral.V, static_cast<int>(k)), context);
  }
  return rig;
}

Animation play(const Rig& rig, const Weights& weights, double fps) {
  Animation animation;
  animation.kind = Animation::Kind::FullMesh;
  animation.fps = fps;
  animation.frame_numbers = weights.frame_numbers;
  animation.frames.reserve(static_cast<size_t>(weights.num_frames()));
  for (int f = 0; f < weights.num_frames(); ++f)
    animation.frames.push_back(rig.evaluate(weights.W.row(f).transpose()));
  return animation;
}

}  // namespace

SampleCase make_sample_case(const SampleOptions& options) {
  if (options.frames < 1)
    throw InputError("sample: --frames must be at least 1 (got " + std::to_string(options.frames) +
                     ")");
  if (!(options.jitter >= 0.0 && options.jitter < 0.2))
    throw InputError("sample: jitter must lie in [0, 0.2) (got " + std::to_string(options.jitter) +
                     ")");
  if (!(options.fps > 0.0) || !std::isfinite(options.fps))
    throw InputError("sample: fps must be positive (got " + std::to_string(options.fps) + ")");

  SampleCase s;
  s.options = options;
  s.grid = make_face_grid(s.layout);
  s.source_proportions = sample_source_proportions().jittered(options.seed * 2 + 1, options.jitter);
  s.target_proportions = sample_target_proportions().jittered(options.seed * 2 + 2, options.jitter);
  const FaceCharacter source(s.layout, s.source_proportions);
  const FaceCharacter target(s.layout, s.target_proportions);
  const Regions regions = sample_regions(s.layout, s.grid);

  s.source_rig = build_rig(source, s.grid, regions, "sample source rig");
  s.target_truth_rig = build_rig(target, s.grid, regions, "sample target truth rig");
  // The target rig is the truth rig without the shapes it lacks (same deltas, no recomputation).
  s.target_rig.neutral = s.target_truth_rig.neutral;
  s.target_rig.regions = regions;
  for (int k = 0; k < s.target_truth_rig.num_shapes(); ++k) {
    const std::string& name = s.target_truth_rig.shape_names[static_cast<size_t>(k)];
    if (sample_expressions()[static_cast<size_t>(k)].in_target_rig)
      s.target_rig.add_shape_delta(name, s.target_truth_rig.deltas[static_cast<size_t>(k)],
                                   "sample target rig");
    else
      s.missing_shapes.push_back(name);
  }

  s.source_weights = make_sample_weights(sample_expressions(), options.frames, options.seed);
  s.source = play(s.source_rig, s.source_weights, options.fps);
  s.truth = play(s.target_truth_rig, s.source_weights, options.fps);
  s.markers = place_sample_markers(s.layout, s.grid);
  return s;
}

RetargetCase SampleCase::to_retarget_case() const {
  RetargetCase c;
  c.source_neutral = source_rig.neutral;
  c.source = source;
  c.target = target_rig;
  c.markers = markers;
  c.truth = truth;
  return c;
}

SampleCaseFiles write_sample_case(const std::filesystem::path& dir, const SampleCase& sample) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(dir) && !fs::is_empty(dir, error)) {
    // Rewriting a sample case: clear the folders it owns, so no stale frame of a longer earlier
    // animation survives to be read back. Anything else is the user's: refuse to write into it.
    if (!fs::is_regular_file(dir / "sample.json")) {
      throw InputError(dir.string() +
                       ": the folder is not empty and holds no sample case (no sample.json); "
                       "choose a new or empty folder");
    }
    for (const char* owned : {"source", "target", "truth"}) fs::remove_all(dir / owned, error);
  }
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw InputError(dir.string() + ": cannot create the case folder (" + error.message() + ")");

  SampleCaseFiles files;
  files.dir = dir;
  files.source_neutral = dir / "source" / "neutral.obj";
  files.source_frames = dir / "source" / "frames";
  files.target_neutral = dir / "target" / "neutral.obj";
  files.target_shapes = dir / "target" / "shapes";
  files.regions = dir / "regions.json";
  files.markers = dir / "markers.json";
  files.truth_frames = dir / "truth";
  files.truth_weights = dir / "truth" / "weights.csv";
  files.truth_shapes = dir / "truth" / "shapes";
  files.manifest = dir / "sample.json";

  write_case(dir, sample.to_retarget_case());
  write_weights_csv(files.truth_weights, sample.source_weights);
  for (const std::string& name : sample.missing_shapes) {
    const int k = sample.target_truth_rig.find_shape(name);
    write_obj(files.truth_shapes / (name + ".obj"),
              with_positions(sample.grid.topology, sample.target_truth_rig.shape_positions(k)));
  }
  write_file_atomically(files.manifest, sample_manifest_json(sample));
  return files;
}

}  // namespace fg::samples
