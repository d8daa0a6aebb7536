#include "cli/batch_status.hpp"

#include <map>
#include <nlohmann/json.hpp>

#include "cli/batch_shot.hpp"
#include "cli/batch_slurm.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

}  // namespace

fs::path default_batch_dir(const fs::path& manifest_file) {
  const fs::path absolute = fs::absolute(manifest_file).lexically_normal();
  return absolute.parent_path() / (absolute.stem().string() + ".batch");
}

BatchState make_batch_state(const BatchManifest& manifest, std::string engine, std::string job) {
  return {std::move(engine),      std::move(job), manifest.graph_file,
          manifest.manifest_file, manifest.shots, utc_timestamp()};
}

void write_batch_state(const fs::path& dir, const BatchState& state) {
  json shots = json::array();
  for (const BatchShot& s : state.shots)
    shots.push_back({{"shot", s.name}, {"out", s.out.string()}, {"line", s.line}});
  const json j = {{"engine", state.engine},
                  {"job", state.job},
                  {"graph", state.graph_file.string()},
                  {"manifest", state.manifest_file.string()},
                  {"started", state.started},
                  {"shots", shots}};
  write_file_atomically(dir / kBatchStateFile,
                        j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

BatchState read_batch_state(const fs::path& dir) {
  const fs::path file = dir / kBatchStateFile;
  if (!fs::exists(file))
    throw InputError("--status " + dir.string() + ": no " + kBatchStateFile +
                     " there (give the batch folder that `facegraph batch` printed)");
  try {
    const json j = json::parse(read_file(file));
    BatchState state{j.at("engine"),
                     j.at("job"),
                     std::string(j.at("graph")),
                     std::string(j.at("manifest")),
                     {},
                     j.value("started", "")};
    for (const json& s : j.at("shots"))
      state.shots.push_back({s.at("shot"), std::string(s.at("out")), {}, s.value("line", 0)});
    return state;
  } catch (const json::exception& e) {
    throw InputError(file.string() + ": not a batch state file (" + e.what() + ")");
  }
}

std::vector<ShotOutcome> batch_outcomes(const BatchState& state, const fs::path& dir) {
  const bool slurm = state.engine == "slurm";
  const std::map<size_t, std::string> queued =
      slurm ? queued_tasks(state.job) : std::map<size_t, std::string>{};
  std::vector<ShotOutcome> outcomes;
  for (size_t i = 0; i < state.shots.size(); ++i) {
    const BatchShot& shot = state.shots[i];
    if (const auto it = queued.find(i); it != queued.end()) {
      outcomes.push_back({shot.name, shot.out, it->second == "PD" ? "pending" : "running", -1,
                          "Slurm task " + state.job + "_" + std::to_string(i) + " " + it->second});
      continue;
    }
    std::optional<ShotRecord> record = read_shot_record(shot.out);
    if (slurm && record && record->job != state.job) record.reset();  // an earlier run's
    ShotOutcome outcome = outcome_of(shot, record);
    if (slurm && !record) {
      const std::string accounted = accounted_state(state.job, i);
      outcome.note = "no result from task " + state.job + "_" + std::to_string(i) +
                     (accounted.empty() ? "" : " (Slurm: " + accounted + ")") + "; see " +
                     (dir / "logs" / ("task-" + std::to_string(i) + ".out")).string() + " and " +
                     (shot.out / kShotLogFile).string();
    }
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

}  // namespace fg::cli
