// The Slurm engine of `facegraph batch`: one sbatch array job, one task per manifest row, each
// task running `facegraph batch GRAPH --manifest M --task $SLURM_ARRAY_TASK_ID` with the same
// absolute binary. The cluster does the scheduling; this only writes, submits and watches.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli/batch_manifest.hpp"
#include "cli/batch_status.hpp"

namespace fg::cli {

struct SlurmOptions {
  std::filesystem::path batch_dir;  // DIR/batch.sbatch, DIR/logs/task-N.out, DIR/batch-state.json
  std::string partition;            // --partition (empty: the cluster's default)
  std::string time;                 // --time, e.g. 01:00:00 (empty: the partition's default)
  std::string mem;                  // --mem, e.g. 8G (empty: the partition's default)
  int max_parallel = 0;             // --array=0-N%K (0: no limit)
  int threads = 0;                  // --cpus-per-task, each shot's --threads (0: Slurm's default)
  std::vector<std::string> sbatch_args;  // more `#SBATCH` lines, verbatim (e.g. --account=fx)
  bool force = false;
};

// The array job script, as written to DIR/batch.sbatch.
std::string sbatch_script(const BatchManifest& manifest, const SlurmOptions& options,
                          const std::string& binary);

// Writes DIR/batch.sbatch, submits it (`sbatch --parsable`) and records the job in
// DIR/batch-state.json. Throws InputError for what the caller can fix (sbatch missing, a
// partition, time or memory the cluster rejects), std::runtime_error for other sbatch failures.
BatchState submit_slurm(const BatchManifest& manifest, const SlurmOptions& options);

// Array index → squeue state code (PD, R, CG, ...) of the job's tasks still queued; empty once
// the job has left the queue.
std::map<std::size_t, std::string> queued_tasks(const std::string& job);

// sacct's "STATE EXITCODE" of one finished array task (e.g. "TIMEOUT 0:0"), or "" when the
// cluster keeps no accounting (or sacct is absent).
std::string accounted_state(const std::string& job, std::size_t index);

// Polls squeue until the job has left the queue (progress lines on stderr), then returns the
// outcomes from the shots' records.
std::vector<ShotOutcome> wait_slurm(const BatchState& state, const std::filesystem::path& dir);

}  // namespace fg::cli
