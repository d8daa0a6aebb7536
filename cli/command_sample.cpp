// `facegraph sample --out DIR [--seed N] [--frames N]`: writes the procedural sample case.
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cli/commands.hpp"
#include "core/io/output_set.hpp"
#include "samples/face_animation.hpp"
#include "samples/sample_case.hpp"
#include "samples/sample_manifest.hpp"

namespace fg::cli {

namespace {

struct SampleArguments {
  std::string out;
  std::uint64_t seed = 1;
  int frames = 100;
};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

void run_sample(const SampleArguments& args) {
  const auto start = std::chrono::steady_clock::now();
  check_only_own_files(args.out);  // before the work, and again when committing
  samples::SampleOptions options;
  options.seed = args.seed;
  options.frames = args.frames;
  const samples::SampleCase sample = samples::make_sample_case(options);
  // The case is written into a staging folder and moved in as one set; over an earlier sample
  // it replaces only what that run wrote, and refuses if anything else is there or was edited.
  OutputSet set(args.out);
  const samples::SampleCaseFiles staged = samples::write_sample_case(set.staging(), sample);
  std::vector<std::filesystem::path> entries;
  for (const auto& entry : std::filesystem::directory_iterator(set.staging()))
    entries.push_back(entry.path().filename());
  set.commit(entries, {"facegraph sample", "", /*only_own_files=*/true});
  const auto final_path = [&](const std::filesystem::path& p) {
    return set.out() / p.lexically_relative(set.staging());
  };
  samples::SampleCaseFiles files = staged;
  files.dir = set.out();
  for (std::filesystem::path* p :
       {&files.source_neutral, &files.source_frames, &files.target_neutral, &files.target_shapes,
        &files.markers, &files.regions, &files.truth_frames, &files.truth_weights,
        &files.truth_shapes, &files.manifest})
    *p = final_path(*p);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const Mesh& mesh = sample.grid.topology;
  std::ostringstream s;
  s << "facegraph sample: wrote a retargeting case to " << files.dir.string() << " (seed "
    << options.seed << ", " << std::fixed << std::setprecision(2) << seconds << " s)\n"
    << "  meshes   source and target: " << mesh.num_vertices() << " vertices, " << mesh.num_faces()
    << " quads each (shared topology; eye and mouth openings)\n"
    << "  source   " << sample.source_rig.num_shapes() << " shapes, " << sample.source.num_frames()
    << " frames\n"
    << "  target   " << sample.target_rig.num_shapes()
    << " shapes: " << join(sample.target_rig.shape_names) << "\n"
    << "  markers  " << sample.markers.indices_in_region("upper").size() << " upper + "
    << sample.markers.indices_in_region("lower").size() << " lower\n"
    << "  missing  " << sample.missing_shapes.size()
    << " shapes the target lacks, peaking (weight >= " << samples::kMissingPeakWeight
    << ") at frames:\n";
  for (const std::string& name : sample.missing_shapes) {
    s << "           " << name << ":";
    const int k = sample.source_weights.find_shape(name);
    for (const samples::WeightPeak& p :
         samples::weight_peaks(sample.source_weights, k, samples::kMissingPeakWeight))
      s << " " << p.frame << " (" << p.weight << ")";
    s << "\n";
  }
  s << "  files    " << files.source_neutral.string() << "\n"
    << "           " << files.source_frames.string() << "/frame_NNNN.obj\n"
    << "           " << files.target_neutral.string() << "\n"
    << "           " << files.target_shapes.string() << "/NAME.obj\n"
    << "           " << files.markers.string() << ", " << files.regions.string() << "\n"
    << "           " << files.truth_frames.string() << "/frame_NNNN.obj (ground-truth target)\n"
    << "           " << files.truth_weights.string() << " (source weights)\n"
    << "           " << files.truth_shapes.string() << "/NAME.obj (target's missing shapes)\n"
    << "           " << files.manifest.string() << "\n";
  std::cout << s.str();
}

}  // namespace

void add_sample_command(CLI::App& app) {
  auto args = std::make_shared<SampleArguments>();
  CLI::App* sub = app.add_subcommand(
      "sample",
      "Write the procedural sample retargeting case (source and target faces, rigs, "
      "animation, markers, ground truth)");
  sub->add_option("--out", args->out, "Folder to write the case into (created if missing)")
      ->required();
  sub->add_option("--seed", args->seed, "Seed of the generator (same seed, same case)")
      ->check(CLI::Validator(  // CLI11 would otherwise wrap -3 to 2^64-3
          [](std::string& text) {
            return text.empty() || text[0] == '-'
                       ? "the seed must be a non-negative integer (got " + text + ")"
                       : std::string();
          },
          "UINT"))
      ->capture_default_str();
  sub->add_option("--frames", args->frames, "Length of the source animation")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->callback([args] { run_sample(*args); });
}

}  // namespace fg::cli
