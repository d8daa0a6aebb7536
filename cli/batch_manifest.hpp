// A shot manifest for `facegraph batch`: a CSV file, one row per shot, columns `shot` (its name),
// `out` (its output folder) and any of the graph's exposed parameters. The manifest → `--set`
// mapping lives here only, so local and Slurm shots run exactly the same options.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cli/graph_runner.hpp"

namespace fg::cli {

struct BatchShot {
  std::string name;                                       // the `shot` column
  std::filesystem::path out;                              // absolute output folder
  std::vector<std::pair<std::string, std::string>> sets;  // exposed name, value (paths absolute)
  int line = 0;                                           // 1-based manifest line
};

struct BatchManifest {
  std::filesystem::path graph_file;      // absolute preset path
  std::filesystem::path manifest_file;   // absolute manifest path
  std::vector<BatchShot> shots;          // in file order
  std::vector<std::string> allow_paths;  // --allow-path folders, passed on to every shot
};

// One CSV record: RFC 4180 quoting ("a,b", "say ""hi""", line breaks inside quotes), unquoted
// fields trimmed; `line` is the 1-based line the record starts on.
struct CsvRecord {
  int line = 0;
  std::vector<std::string> fields;
};

// Splits CSV text into records; blank lines and lines starting with '#' are skipped, a UTF-8
// byte-order mark is ignored. Throws InputError naming `path` and the line of an unterminated
// quote or of text after a closing quote.
std::vector<CsvRecord> parse_csv_records(const std::string& text,
                                         const std::filesystem::path& path);

// Reads and validates the whole manifest against the preset before anything runs: the header
// (unknown, duplicated or missing columns), every row (field count, empty or duplicated shot
// name or out folder, values the parameter rejects, input files that do not exist). Relative
// `out` folders and Path values resolve against the manifest's folder; an empty cell keeps the
// preset's value. Throws InputError "MANIFEST:LINE: column 'NAME': ...". A task running one row
// passes check_inputs = false: the other rows' input files are not its concern.
// `allow_paths` are the --allow-path folders of the path policy (cli/path_policy.hpp).
BatchManifest read_manifest(const std::filesystem::path& graph_file,
                            const std::filesystem::path& manifest_file, bool check_inputs = true,
                            const std::vector<std::string>& allow_paths = {});

// The `facegraph run` options of one shot (its --set list and --out folder).
RunOptions shot_run_options(const BatchManifest& manifest, const BatchShot& shot, int threads);

}  // namespace fg::cli
