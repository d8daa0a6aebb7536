// A run's outputs as one set. Every output is written into a staging folder inside the output
// folder; when all of them are complete they are moved into place together under the folder's
// commit lock, the previous run's outputs that this run did not write again are removed, and a
// manifest (facegraph-run.json) names the run behind every file. A killed or failed run changes
// nothing in the output folder; two runs into one folder leave one run's complete set.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fg {

inline constexpr const char* kRunManifestName = "facegraph-run.json";

struct OutputManifestFile {
  std::string path;  // relative to the output folder, '/' separated
  std::uintmax_t bytes = 0;
  std::int64_t mtime_ns = 0;  // modification time when the run committed it
};

struct OutputManifest {
  std::string run;    // the run id, also in the run's report.json
  std::string state;  // "complete", or "committing" if the run died while moving files in
  std::string host, command, preset, finished;
  std::int64_t pid = 0;
  std::vector<std::string> entries;       // what the run wrote: files and folders, relative
  std::vector<OutputManifestFile> files;  // every file of those entries
  std::vector<std::string> replacing;     // "committing" only: the entries being replaced
  std::string staging;  // "committing" only: the run's staging folder (a name inside out)
};

// The manifest of `out`, or nothing if it has none; throws InputError if it is malformed.
std::optional<OutputManifest> read_output_manifest(const std::filesystem::path& out);

// Throws InputError naming the first file in `out` that is not one its manifest lists unchanged
// (same size and modification time), i.e. one the last run did not write or that was edited
// since. A missing or empty folder passes.
void check_only_own_files(const std::filesystem::path& out);
void check_only_own_files(const std::filesystem::path& out,
                          const std::optional<OutputManifest>& previous);

struct OutputCommitOptions {
  std::string command;  // recorded in the manifest ("facegraph run")
  std::string preset;   // recorded in the manifest (the preset file, when there is one)
  // Refuse unless every file already in the output folder is one the previous run wrote and
  // nobody has changed since (same size and modification time): `facegraph sample` replaces a
  // whole case and must not delete a file the user put there or edited.
  bool only_own_files = false;
};

class OutputSet {
 public:
  // Creates `out` and the staging folder `out/.facegraph-stage-<host>-<pid>-<n>`. A commit that a
  // process of this host died in (SIGKILL while moving files in: the manifest says "committing")
  // is finished first, from its staging folder, so that the folder holds that run's whole set;
  // then the staging folders of this host's processes that no longer run are removed. Throws
  // InputError naming `out` if it cannot be created.
  explicit OutputSet(std::filesystem::path out);
  ~OutputSet();  // removes the staging folder (what is left in it)
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // "<UTC time>-<host>-<pid>-<random>": unique across hosts and runs.
  const std::string& run_id() const { return run_id_; }
  const std::filesystem::path& out() const { return out_; }
  const std::filesystem::path& staging() const { return staging_; }
  // Where the output `relative` (to out) is written before the commit.
  std::filesystem::path staged(const std::filesystem::path& relative) const;

  // Moves the staged `entries` (paths relative to out: files or folders; an entry inside another
  // moves with it) into out, each replacing what was there, removes the previous manifest's
  // entries this run does not write, and writes the manifest. SIGINT, SIGTERM and SIGHUP wait
  // until it is done. Throws InputError, with nothing moved, if an entry would replace a
  // non-empty folder that no earlier run wrote (a user's folder) or `options` forbid the commit.
  void commit(const std::vector<std::filesystem::path>& entries,
              const OutputCommitOptions& options);

 private:
  std::filesystem::path out_, staging_;
  std::string run_id_;
};

// True if `relative` (lexically normalised) stays inside the folder it is relative to.
bool stays_inside(const std::filesystem::path& relative);

}  // namespace fg
