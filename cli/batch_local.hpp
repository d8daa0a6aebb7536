// The local engine of `facegraph batch`: every shot is its own `facegraph batch --task I`
// process, at most `jobs` at a time; a failed shot does not stop the others; SIGINT / SIGTERM
// stop the running shots (SIGTERM to each) and start no more.
#pragma once

#include <vector>

#include "cli/batch_manifest.hpp"
#include "cli/batch_summary.hpp"

namespace fg::cli {

struct LocalOptions {
  int jobs = 0;     // parallel shots; 0: one per core
  int threads = 0;  // threads per shot; 0: cores / jobs (at least 1)
  bool force = false;
};

// Runs every shot and returns their outcomes in manifest order (progress lines on stderr).
// `interrupted` is set when a signal stopped the batch.
std::vector<ShotOutcome> run_local(const BatchManifest& manifest, const LocalOptions& options,
                                   bool& interrupted);

}  // namespace fg::cli
