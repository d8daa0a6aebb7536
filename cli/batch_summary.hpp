// The summary of a batch, the same for every engine and for `facegraph batch --status`: one row
// per shot (status, seconds, the report's key figures, the output folder) and the exit code.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/batch_manifest.hpp"
#include "cli/batch_shot.hpp"

namespace fg::cli {

struct ShotOutcome {
  std::string shot;
  std::filesystem::path out;
  std::string status;   // done | skipped | failed | cancelled | pending | running
  double seconds = -1;  // of the run; < 0 when not known
  std::string note;     // why it failed, where to look
};

// A finished shot from its record; without a record (the task died before writing it) it failed.
ShotOutcome outcome_of(const BatchShot& shot, const std::optional<ShotRecord>& record);

// The table (with each shot's OUT/report.json figures when it exists) and a closing count line.
std::string summary_table(const std::vector<ShotOutcome>& outcomes);

// 3 while any shot is pending or running (the batch is not over), else 1 if any failed or was
// cancelled, else 0.
int summary_exit_code(const std::vector<ShotOutcome>& outcomes);

}  // namespace fg::cli
