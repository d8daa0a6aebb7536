#include "cli/batch_manifest.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/text.hpp"
#include "graph/error.hpp"
#include "graph/graph.hpp"
#include "graph/preset.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

// One row's shot: name, absolute out folder and the --set values (relative paths made absolute
// against the manifest's folder, every value checked by its parameter).
BatchShot parse_shot_row(const CsvRecord& record, const CsvRecord& header,
                         const std::map<std::string, graph::ParamSpec>& specs,
                         const fs::path& path) {
  const fs::path folder = path.parent_path();
  const std::string at = file_line(path, record.line);
  BatchShot shot;
  shot.line = record.line;
  for (size_t c = 0; c < header.fields.size(); ++c) {
    const std::string& column = header.fields[c];
    const std::string& value = record.fields[c];
    const std::string where = at + ": column '" + column + "'";
    if (column == "shot" || column == "out") {
      if (value.empty()) throw InputError(where + " is empty");
      if (column == "shot") {
        if (value.find_first_of("/\\\n") != std::string::npos)
          throw InputError(where + ": a shot name may not hold '/', '\\' or a line break");
        shot.name = value;
      } else {
        shot.out = (folder / value).lexically_normal();
        if (shot.out.filename().empty()) shot.out = shot.out.parent_path();  // "shots/sh010/"
      }
      continue;
    }
    if (value.empty()) continue;  // keep the preset's value
    const graph::ParamSpec& spec = specs.at(column);
    std::string text = value;
    if (spec.kind == graph::ParamKind::Path && fs::path(value).is_relative())
      text = (folder / value).lexically_normal().string();
    try {
      graph::parse_param(spec, text, where);
    } catch (const graph::EditError& e) {
      throw InputError(e.what());
    }
    shot.sets.emplace_back(column, text);
  }
  return shot;
}

}  // namespace

std::vector<CsvRecord> parse_csv_records(const std::string& text, const fs::path& path) {
  std::vector<CsvRecord> records;
  const size_t n = text.size();
  size_t i = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  int line = 1;
  while (i < n) {
    const size_t eol = std::min(text.find('\n', i), n);
    const std::string first = trim(text.substr(i, eol - i));
    if (first.empty() || first[0] == '#') {  // blank or comment line
      i = eol + 1;
      ++line;
      continue;
    }
    CsvRecord record{line, {}};
    for (;;) {  // one field per pass
      while (i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
      std::string field;
      if (i < n && text[i] == '"') {
        for (++i;;) {
          if (i >= n)
            throw InputError(file_line(path, record.line) + ": unterminated quoted field");
          const char c = text[i++];
          if (c == '"' && i < n && text[i] == '"') {
            field += '"';
            ++i;
          } else if (c == '"') {
            break;
          } else {
            line += c == '\n';
            field += c;
          }
        }
        while (i < n && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
        if (i < n && text[i] != ',' && text[i] != '\n')
          throw InputError(file_line(path, line) + ": text after the closing quote of field " +
                           std::to_string(record.fields.size() + 1));
      } else {
        while (i < n && text[i] != ',' && text[i] != '\n') field += text[i++];
        field = trim(field);
      }
      record.fields.push_back(std::move(field));
      if (i < n && text[i] == ',') {
        ++i;
        continue;
      }
      ++i;  // past the line break (or the end)
      ++line;
      break;
    }
    records.push_back(std::move(record));
  }
  return records;
}

BatchManifest read_manifest(const fs::path& graph_file, const fs::path& manifest_file,
                            bool check_inputs, const std::vector<std::string>& allow_paths) {
  BatchManifest manifest;
  manifest.graph_file = fs::absolute(graph_file).lexically_normal();
  manifest.manifest_file = fs::absolute(manifest_file).lexically_normal();
  manifest.allow_paths = allow_paths;
  const fs::path& path = manifest.manifest_file;
  const std::unique_ptr<graph::Graph> g =
      load_preset_confined(manifest.graph_file.string(), allow_paths);

  const std::vector<CsvRecord> records = parse_csv_records(read_file(path), path);
  if (records.empty()) throw InputError(path.string() + ": empty manifest (no header row)");
  const CsvRecord& header = records.front();
  std::map<std::string, graph::ParamSpec> specs;
  for (const graph::ExposedParam& e : g->exposed()) specs.emplace(e.name, g->exposed_spec(e.name));
  std::set<std::string> seen;
  for (const std::string& column : header.fields) {
    const std::string where = file_line(path, header.line) + ": column '" + column + "'";
    if (column.empty()) throw InputError(file_line(path, header.line) + ": a column has no name");
    if (!seen.insert(column).second) throw InputError(where + " appears twice");
    if (column != "shot" && column != "out" && !specs.count(column))
      throw InputError(
          where + ": " + manifest.graph_file.string() +
          " exposes no such parameter (columns: shot, out and any of: " + exposed_names(*g) + ")");
  }
  for (const char* required : {"shot", "out"})
    if (!seen.count(required))
      throw InputError(file_line(path, header.line) + ": no '" + required +
                       "' column (the manifest needs shot, out and exposed parameter columns)");
  if (records.size() == 1) throw InputError(path.string() + ": the manifest has no shot rows");

  std::map<std::string, int> names, outs;
  for (size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& record = records[r];
    const std::string at = file_line(path, record.line);
    if (record.fields.size() != header.fields.size())
      throw InputError(at + ": " + std::to_string(record.fields.size()) +
                       " fields where the header has " + std::to_string(header.fields.size()));
    BatchShot shot = parse_shot_row(record, header, specs, path);
    if (const auto [it, fresh] = names.emplace(shot.name, record.line); !fresh)
      throw InputError(at + ": column 'shot': '" + shot.name + "' is already the shot of line " +
                       std::to_string(it->second));
    if (const auto [it, fresh] = outs.emplace(shot.out.string(), record.line); !fresh)
      throw InputError(at + ": column 'out': '" + shot.out.string() +
                       "' is already the output folder of line " + std::to_string(it->second));
    manifest.shots.push_back(std::move(shot));
  }
  // Input files last, so that a manifest's own mistakes are reported first.
  for (const BatchShot& shot : manifest.shots) {
    if (!check_inputs) break;
    try {
      prepare_graph(shot_run_options(manifest, shot, 1));
    } catch (const InputError& e) {
      throw InputError(file_line(path, shot.line) + ": shot '" + shot.name + "': " + e.what());
    }
  }
  return manifest;
}

RunOptions shot_run_options(const BatchManifest& manifest, const BatchShot& shot, int threads) {
  RunOptions options;
  options.graph_file = manifest.graph_file.string();
  for (const auto& [name, value] : shot.sets) options.sets.push_back(name + "=" + value);
  options.out = shot.out.string();
  options.threads = threads;
  options.log = "json";
  options.allow_paths = manifest.allow_paths;
  return options;
}

}  // namespace fg::cli
