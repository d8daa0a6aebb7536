// One shot of a batch, run in its own process (`facegraph batch GRAPH --manifest M --task I`, the
// same for the local engine and for a Slurm array task): the up-to-date check, the run with its
// log in the shot's folder, and the shot's record, OUT/batch.json.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "cli/batch_manifest.hpp"

namespace fg::cli {

inline constexpr const char* kShotRecordFile = "batch.json";
inline constexpr const char* kShotLogFile = "facegraph.log";

// OUT/batch.json: what the last run of a shot did.
struct ShotRecord {
  std::string shot;
  std::string status;  // done | failed | skipped
  int exit_code = 0;   // of the run (0 done, 1 evaluation failed, 2 bad input)
  double seconds = 0;  // of the last real run (a skip keeps it)
  std::string key;     // up-to-date key of the inputs the outputs were made from (done/skipped)
  std::string job;     // Slurm array job id, or "local"
  std::string host;
  std::string finished;  // UTC, ISO 8601
};

// Now, UTC, ISO 8601 ("2026-12-13T13:22:49Z"): the time stamps of records and batch states.
std::string utc_timestamp();

// nullopt if OUT/batch.json is missing or unreadable.
std::optional<ShotRecord> read_shot_record(const std::filesystem::path& out);
void write_shot_record(const std::filesystem::path& out, const ShotRecord& record);

// 32 hex digits over the graph file's bytes, the shot's parameters (sorted by name) and the
// content of every file each loader parameter reads (every file under a folder parameter).
std::string shot_key(const BatchManifest& manifest, const BatchShot& shot);

// Runs shot `index` in this process unless it is up to date (or `force`): stdout and stderr go
// to OUT/facegraph.log, then OUT/batch.json is written. Returns 0 done or skipped, 1 failed.
int run_shot_task(const BatchManifest& manifest, std::size_t index, bool force, int threads);

}  // namespace fg::cli
