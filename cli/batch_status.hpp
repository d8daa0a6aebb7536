// A batch's own folder (default MANIFEST_FOLDER/MANIFEST_STEM.batch): DIR/batch-state.json says
// what was started (engine, Slurm job id, graph, manifest, every shot's output folder), so that
// `facegraph batch --status DIR` can report on it later, from any machine seeing the folder.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cli/batch_manifest.hpp"
#include "cli/batch_summary.hpp"

namespace fg::cli {

inline constexpr const char* kBatchStateFile = "batch-state.json";

struct BatchState {
  std::string engine;  // local | slurm
  std::string job;     // Slurm array job id ("local" for the local engine)
  std::filesystem::path graph_file, manifest_file;
  std::vector<BatchShot> shots;  // name and out of every row, in array-index order
  std::string started;           // UTC, ISO 8601
};

std::filesystem::path default_batch_dir(const std::filesystem::path& manifest_file);

BatchState make_batch_state(const BatchManifest& manifest, std::string engine, std::string job);
void write_batch_state(const std::filesystem::path& dir, const BatchState& state);
// Throws InputError naming DIR if it holds no batch-state.json (or an unreadable one).
BatchState read_batch_state(const std::filesystem::path& dir);

// Every shot's outcome now: queued Slurm tasks are pending or running (squeue), finished ones
// report their OUT/batch.json if it was written by this job, else they failed.
std::vector<ShotOutcome> batch_outcomes(const BatchState& state, const std::filesystem::path& dir);

}  // namespace fg::cli
