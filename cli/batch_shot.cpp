#include "cli/batch_shot.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "graph/graph.hpp"
#include "graph/hash.hpp"
#include "nodes/face_nodes.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void hash_file_content(graph::Hasher& h, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read it");
  std::vector<char> buffer(1 << 16);
  std::uint64_t size = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<size_t>(in.gcount());
    h.bytes(buffer.data(), got);
    size += got;
  }
  h.u64(size);
}

// A file's content; a folder's files (sorted, with their relative paths); a missing path as such.
void hash_input(graph::Hasher& h, const fs::path& path) {
  h.string(path.string());
  if (fs::is_regular_file(path)) {
    hash_file_content(h, path);
  } else if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(path))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    h.u64(files.size());
    for (const fs::path& f : files) {
      h.string(f.lexically_relative(path).string());
      hash_file_content(h, f);
    }
  } else {
    h.string("(missing)");
  }
}

std::string host_name() {
  char buf[256] = {};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

// Sends this process's stdout and stderr to `log` (truncated) for the rest of its life.
void redirect_output(const fs::path& log) {
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(log.string() + ": cannot write the shot's log");
  std::cout.flush();
  std::cerr.flush();
  dup2(fd, STDOUT_FILENO);
  dup2(fd, STDERR_FILENO);
  close(fd);
}

}  // namespace

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::optional<ShotRecord> read_shot_record(const fs::path& out) {
  try {
    const json j = json::parse(read_file(out / kShotRecordFile));
    ShotRecord r;
    r.shot = j.value("shot", "");
    r.status = j.value("status", "");
    r.exit_code = j.value("exit_code", 0);
    r.seconds = j.value("seconds", 0.0);
    r.key = j.value("key", "");
    r.job = j.value("job", "");
    r.host = j.value("host", "");
    r.finished = j.value("finished", "");
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void write_shot_record(const fs::path& out, const ShotRecord& r) {
  const json j = {{"shot", r.shot},       {"status", r.status},    {"exit_code", r.exit_code},
                  {"seconds", r.seconds}, {"key", r.key},          {"job", r.job},
                  {"host", r.host},       {"finished", r.finished}};
  write_file_atomically(out / kShotRecordFile,
                        j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

std::string shot_key(const BatchManifest& manifest, const BatchShot& shot) {
  graph::Hasher h;
  h.string("facegraph batch key 1");
  h.string(read_file(manifest.graph_file));
  std::vector<std::pair<std::string, std::string>> sets = shot.sets;
  std::sort(sets.begin(), sets.end());
  h.u64(sets.size());
  for (const auto& [name, value] : sets) h.string(name).string(value);
  // Every loader's path after the overrides, exposed or not; Export paths are outputs.
  const std::unique_ptr<graph::Graph> g = prepare_graph(shot_run_options(manifest, shot, 1));
  for (graph::NodeId id : g->nodes()) {
    if (g->type(id) == nodes::kExport) continue;
    for (const graph::ParamSpec& spec : g->node(id)->params()) {
      if (spec.kind != graph::ParamKind::Path) continue;
      const fs::path value = std::get<std::string>(g->param(id, spec.name));
      if (value.empty()) continue;
      hash_input(h, value.is_absolute() ? value : fs::path(g->base_dir()) / value);
    }
  }
  return h.finish().to_hex();
}

int run_shot_task(const BatchManifest& manifest, std::size_t index, bool force, int threads) {
  const BatchShot& shot = manifest.shots.at(index);
  fs::create_directories(shot.out);
  std::string key;  // stays empty if an input vanished: the run below logs why it fails
  try {
    key = shot_key(manifest, shot);
  } catch (const InputError&) {
  }
  const char* slurm_job = std::getenv("SLURM_ARRAY_JOB_ID");
  const std::string job = slurm_job ? slurm_job : "local";
  std::optional<ShotRecord> previous = read_shot_record(shot.out);
  if (!force && !key.empty() && previous &&
      (previous->status == "done" || previous->status == "skipped") && previous->key == key) {
    previous->status = "skipped";
    previous->job = job;
    write_shot_record(shot.out, *previous);
    std::cout << "facegraph batch: shot " << shot.name << ": skipped (up to date)\n";
    return 0;
  }
  // A run that dies half-way must not leave the record of an earlier success behind.
  fs::remove(shot.out / kShotRecordFile);
  std::cout << "facegraph batch: shot " << shot.name << " (" << manifest.manifest_file.string()
            << ":" << shot.line << ") logs to " << (shot.out / kShotLogFile).string() << std::endl;
  redirect_output(shot.out / kShotLogFile);

  const auto start = std::chrono::steady_clock::now();
  const int code = run_graph(shot_run_options(manifest, shot, threads));
  std::cout.flush();
  ShotRecord record;
  record.shot = shot.name;
  record.status = code == 0 ? "done" : "failed";
  record.exit_code = code;
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record.key = code == 0 ? key : "";
  record.job = job;
  record.host = host_name();
  record.finished = utc_timestamp();
  write_shot_record(shot.out, record);
  return code == 0 ? 0 : 1;
}

}  // namespace fg::cli
