#include "cli/batch_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string number(double value, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

// frames, added shapes, final marker and surface RMS (mean over frames) of OUT/report.json.
std::vector<std::string> report_figures(const fs::path& out) {
  std::vector<std::string> figures(4);
  try {
    const json summary = json::parse(read_file(out / "report.json")).at("summary");
    figures[0] = std::to_string(summary.value("frames", 0));
    figures[1] = std::to_string(summary.value("shapes_added", 0));
    if (summary.contains("marker_rms_final"))
      figures[2] = number(summary["marker_rms_final"].value("mean", 0.0), "%.4g");
    if (summary.contains("surface_rms_final"))
      figures[3] = number(summary["surface_rms_final"].value("mean", 0.0), "%.4g");
  } catch (const std::exception&) {
    // No report (or not one of ours): the columns stay empty.
  }
  return figures;
}

}  // namespace

ShotOutcome outcome_of(const BatchShot& shot, const std::optional<ShotRecord>& record) {
  ShotOutcome o{shot.name, shot.out, "failed", -1, ""};
  const std::string log = (shot.out / kShotLogFile).string();
  if (!record) {
    o.note = "no " + std::string(kShotRecordFile) + " (the task died early); see " + log;
    return o;
  }
  o.status = record->status;
  if (record->status != "skipped") o.seconds = record->seconds;
  if (record->status == "skipped") o.note = "up to date";
  if (record->status == "failed")
    o.note = "exit " + std::to_string(record->exit_code) + "; see " + log;
  return o;
}

std::string summary_table(const std::vector<ShotOutcome>& outcomes) {
  const std::vector<std::string> header = {"shot",  "status",     "seconds",     "frames",
                                           "added", "marker_rms", "surface_rms", "out"};
  std::vector<std::vector<std::string>> rows = {header};
  std::map<std::string, int> counts;
  for (const ShotOutcome& o : outcomes) {
    std::vector<std::string> row = {o.shot, o.status,
                                    o.seconds < 0 ? "-" : number(o.seconds, "%.1f")};
    const std::vector<std::string> figures = report_figures(o.out);
    if (o.status == "done" || o.status == "skipped")
      row.insert(row.end(), figures.begin(), figures.end());
    else
      row.insert(row.end(), 4, "");
    row.push_back(o.out.string() + (o.note.empty() ? "" : "  (" + o.note + ")"));
    rows.push_back(std::move(row));
    ++counts[o.status];
  }
  std::vector<size_t> width(header.size(), 0);
  for (const auto& row : rows)
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  std::string text;
  for (const auto& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) {
      const bool last = c + 1 == row.size();
      const bool numeric = c >= 2 && !last;
      const std::string pad(last ? 0 : width[c] - row[c].size(), ' ');
      text += numeric ? pad + row[c] : row[c] + pad;
      if (!last) text += "  ";
    }
    text += "\n";
  }
  text += std::to_string(outcomes.size()) + " shots:";
  bool first = true;
  for (const char* status : {"done", "skipped", "failed", "cancelled", "pending", "running"}) {
    if (!counts.count(status)) continue;
    text += std::string(first ? " " : ", ") + std::to_string(counts[status]) + " " + status;
    first = false;
  }
  return text + "\n";
}

int summary_exit_code(const std::vector<ShotOutcome>& outcomes) {
  bool failed = false, waiting = false;
  for (const ShotOutcome& o : outcomes) {
    failed = failed || o.status == "failed" || o.status == "cancelled";
    waiting = waiting || o.status == "pending" || o.status == "running";
  }
  return waiting ? 3 : failed ? 1 : 0;
}

}  // namespace fg::cli
