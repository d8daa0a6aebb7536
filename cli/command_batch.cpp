// `facegraph batch GRAPH --manifest shots.csv [--engine local|slurm] ...`: one preset over many
// shots (docs/farm.md). The wiring only; cli/batch_*.cpp do the work.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/batch_local.hpp"
#include "cli/batch_manifest.hpp"
#include "cli/batch_shot.hpp"
#include "cli/batch_slurm.hpp"
#include "cli/batch_status.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"

namespace fg::cli {
namespace {

struct BatchOptions {
  std::string graph, manifest, engine = "local", batch_dir, status_dir;
  int jobs = 0, task = -1;
  bool wait = false;
  std::vector<std::string> allow_paths;
  LocalOptions local;
  SlurmOptions slurm;
};

[[noreturn]] void finish(const std::vector<ShotOutcome>& outcomes) {
  std::cout << summary_table(outcomes) << std::flush;
  throw ExitCode{summary_exit_code(outcomes)};
}

void run_batch(BatchOptions& o) {
  if (!o.status_dir.empty()) {
    const BatchState state = read_batch_state(o.status_dir);
    std::cout << "batch " << o.status_dir << ": " << state.engine
              << (state.engine == "slurm" ? " job " + state.job : "") << ", started "
              << state.started << "\n";
    finish(batch_outcomes(state, o.status_dir));
  }
  if (o.graph.empty() || o.manifest.empty())
    throw InputError("batch: give GRAPH and --manifest FILE (or --status DIR)");
  if (o.task >= 0) {
    const BatchManifest manifest = read_manifest(o.graph, o.manifest, false, o.allow_paths);
    if (static_cast<size_t>(o.task) >= manifest.shots.size())
      throw InputError("--task " + std::to_string(o.task) + ": " + o.manifest + " has " +
                       std::to_string(manifest.shots.size()) + " shots (tasks 0-" +
                       std::to_string(manifest.shots.size() - 1) + ")");
    if (const int code =
            run_shot_task(manifest, static_cast<size_t>(o.task), o.local.force, o.local.threads);
        code != 0)
      throw ExitCode{code};
    return;
  }
  if (o.engine == "local") {
    const SlurmOptions& s = o.slurm;
    for (const auto& [given, name] : {std::pair{!s.partition.empty(), "--partition"},
                                      {!s.time.empty(), "--time"},
                                      {!s.mem.empty(), "--mem"},
                                      {s.max_parallel > 0, "--max-parallel"},
                                      {!s.sbatch_args.empty(), "--sbatch-arg"},
                                      {o.wait, "--wait"}})
      if (given) throw InputError(std::string(name) + " applies to --engine slurm only");
  } else if (o.jobs > 0) {
    throw InputError("--jobs applies to --engine local only (use --max-parallel on Slurm)");
  }
  const BatchManifest manifest = read_manifest(o.graph, o.manifest, true, o.allow_paths);
  const std::filesystem::path dir = o.batch_dir.empty() ? default_batch_dir(manifest.manifest_file)
                                                        : std::filesystem::path(o.batch_dir);
  if (o.engine == "local") {
    o.local.jobs = o.jobs;
    write_batch_state(dir, make_batch_state(manifest, "local", "local"));
    bool interrupted = false;
    const std::vector<ShotOutcome> outcomes = run_local(manifest, o.local, interrupted);
    if (interrupted) {
      std::cout << summary_table(outcomes) << std::flush;
      throw ExitCode{130};
    }
    finish(outcomes);
  }
  o.slurm.batch_dir = dir;
  o.slurm.threads = o.local.threads;
  o.slurm.force = o.local.force;
  const BatchState state = submit_slurm(manifest, o.slurm);
  std::cout << "submitted Slurm job " << state.job << " (" << manifest.shots.size()
            << " tasks): " << (dir / "batch.sbatch").string() << "\n"
            << "follow it with: facegraph batch --status " << dir.string()
            << "    cancel it with: scancel " << state.job << "\n"
            << std::flush;
  if (o.wait) finish(wait_slurm(state, dir));
}

}  // namespace

void add_batch_command(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run a graph preset over every shot of a CSV manifest, locally or on Slurm");
  cmd->add_option("graph", o->graph, "Graph preset (.json)")->check(CLI::ExistingFile);
  cmd->add_option("--manifest", o->manifest,
                  "Shot manifest (.csv): columns shot, out and exposed parameters")
      ->check(CLI::ExistingFile);
  cmd->add_option("--engine", o->engine, "Where the shots run")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Local engine: shots at once (0: one per core)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", o->local.threads,
                  "Threads per shot (local 0: cores / jobs; slurm: --cpus-per-task)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--force", o->local.force, "Run shots even if their outputs are up to date");
  cmd->add_option("--allow-path", o->allow_paths,
                  "A folder the preset may read or write outside its own folder and a shot's out "
                  "(repeatable; passed on to every shot, logged in its facegraph.log)");
  cmd->add_option("--batch-dir", o->batch_dir,
                  "Folder of the batch script, task logs and state (default: MANIFEST.batch "
                  "beside the manifest)");
  cmd->add_option("--partition", o->slurm.partition, "Slurm: sbatch --partition");
  cmd->add_option("--time", o->slurm.time, "Slurm: sbatch --time per shot, e.g. 1:00:00");
  cmd->add_option("--mem", o->slurm.mem, "Slurm: sbatch --mem per shot, e.g. 8G");
  cmd->add_option("--max-parallel", o->slurm.max_parallel,
                  "Slurm: at most K shots running at once (--array=...%K)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sbatch-arg", o->slurm.sbatch_args,
                  "Slurm: one more #SBATCH line, verbatim (repeatable), e.g. --account=fx")
      ->allow_extra_args(false);
  cmd->add_flag("--wait", o->wait, "Slurm: wait for the job and print the summary");
  cmd->add_option("--status", o->status_dir, "Print the summary of the batch in this folder");
  cmd->add_option("--task", o->task, "Run manifest row N (0-based) only: what each shot runs")
      ->group("");
  cmd->callback([o] { run_batch(*o); });
}

}  // namespace fg::cli
