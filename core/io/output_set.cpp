#include "core/io/output_set.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kStagingPrefix = ".facegraph-stage-";
constexpr const char* kLockName = ".facegraph-run.lock";

std::string utc_now(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

std::string new_run_id() {
  std::random_device random;
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "%06x", static_cast<unsigned>(random() & 0xffffff));
  return utc_now("%Y%m%dT%H%M%SZ") + "-" + host_tag() + "-" + std::to_string(::getpid()) + "-" +
         suffix;
}

// The commit lock of an output folder: a POSIX record lock (fcntl), which NFS (NLM, v4) and
// Lustre carry across hosts, on a lock file that stays; the kernel releases it if we die.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder) {
    const fs::path file = folder / kLockName;
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw InputError(file.string() + ": cannot open the commit lock: " + std::strerror(errno));
    struct flock lock {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;
    while (::fcntl(fd_, F_SETLKW, &lock) != 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd_);
      throw InputError(file.string() + ": cannot take the commit lock: " + std::strerror(error));
    }
  }
  ~FolderLock() { ::close(fd_); }  // closing releases the lock
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

volatile sig_atomic_t held_signal = 0;
extern "C" void remember_signal(int signal) {
  held_signal = signal;
}

// SIGINT, SIGTERM and SIGHUP wait while the files move: a process-directed signal may land on any
// thread (the TBB workers too), so masking this thread would not do; their handlers only note the
// signal, which is raised again with the earlier handling once the commit is done. An ignored
// signal stays ignored.
class HeldSignals {
 public:
  HeldSignals() {
    held_signal = 0;
    for (size_t i = 0; i < kSignals.size(); ++i) {
      struct sigaction note {};
      note.sa_handler = remember_signal;
      sigemptyset(&note.sa_mask);
      ::sigaction(kSignals[i], nullptr, &previous_[i]);
      if (previous_[i].sa_handler != SIG_IGN) ::sigaction(kSignals[i], &note, nullptr);
    }
  }
  ~HeldSignals() {
    for (size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &previous_[i], nullptr);
    if (held_signal != 0) ::raise(held_signal);
  }
  HeldSignals(const HeldSignals&) = delete;
  HeldSignals& operator=(const HeldSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> previous_{};
};

void fsync_folder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Nanoseconds since the Unix epoch (std::filesystem's clock has another epoch in libstdc++).
std::int64_t mtime_ns(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return 0;
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
}

bool is_bookkeeping(const std::string& name) {
  return name == kRunManifestName || name == kLockName || name.rfind(kStagingPrefix, 0) == 0;
}

// Every regular file of the entries, as the manifest lists them.
std::vector<OutputManifestFile> files_of(const fs::path& out,
                                         const std::vector<std::string>& entries) {
  std::vector<OutputManifestFile> files;
  const auto add = [&](const fs::path& file) {
    std::error_code ec;
    files.push_back(
        {file.lexically_relative(out).generic_string(), fs::file_size(file, ec), mtime_ns(file)});
  };
  for (const std::string& entry : entries) {
    const fs::path path = out / entry;
    std::error_code ec;
    if (fs::is_directory(path)) {
      for (fs::recursive_directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file()) add(it->path());
    } else if (fs::is_regular_file(path)) {
      add(path);
    }
  }
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.path < b.path; });
  return files;
}

json manifest_json(const OutputManifest& m) {
  json files = json::array();
  for (const OutputManifestFile& f : m.files)
    files.push_back({{"path", f.path}, {"bytes", f.bytes}, {"mtime_ns", f.mtime_ns}});
  json j = {{"run", m.run},           {"state", m.state},     {"host", m.host},
            {"pid", m.pid},           {"command", m.command}, {"preset", m.preset},
            {"finished", m.finished}, {"entries", m.entries}, {"files", files}};
  if (!m.replacing.empty()) j["replacing"] = m.replacing;
  if (!m.staging.empty()) j["staging"] = m.staging;
  return j;
}

// Normalised, relative, inside out and not one of the set's own files; nested entries dropped.
std::vector<std::string> normalised_entries(const fs::path& out,
                                            const std::vector<fs::path>& entries) {
  std::vector<std::string> names;
  for (const fs::path& e : entries) {
    const fs::path n = e.lexically_normal();
    if (n.empty() || n.is_absolute() || !stays_inside(n) || n == "." ||
        is_bookkeeping(n.begin()->string()))
      throw InputError((out / e).string() + ": not an output path inside " + out.string());
    names.push_back(n.generic_string());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::vector<std::string> outer;
  for (const std::string& n : names)
    if (outer.empty() || n.rfind(outer.back() + "/", 0) != 0) outer.push_back(n);
  return outer;
}

void write_manifest(const fs::path& out, const OutputManifest& manifest) {
  write_file_atomically(
      out / kRunManifestName,
      manifest_json(manifest).dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

// The moves of a commit whose manifest (state "committing") is written: each staged entry
// replaces its old self, then the replaced run's entries that this one does not write again are
// removed. An entry no longer staged was moved in already, so a commit cut short by SIGKILL is
// finished by running this again.
void move_entries_in(const fs::path& out, const fs::path& staging, const OutputManifest& manifest) {
  // A file replaces its old self in one rename; a folder (or a change of kind) needs two, the
  // old one going into the staging folder, which is removed afterwards.
  const fs::path replaced = staging / ".replaced";
  int n = 0;
  for (const std::string& e : manifest.entries) {
    const fs::path target = out / e, staged = staging / e;
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(staged, ec))) continue;  // moved in already
    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
    const bool two_steps = fs::is_directory(target) || fs::is_directory(staged);
    if (two_steps && fs::exists(target)) {
      fs::create_directories(replaced, ec);
      while (fs::exists(replaced / std::to_string(n))) ++n;
      fs::rename(target, replaced / std::to_string(n++), ec);
      if (ec)
        throw InputError(target.string() + ": cannot move the old output aside: " + ec.message());
    }
    fs::rename(staged, target, ec);
    if (ec) throw InputError(target.string() + ": cannot move the output in: " + ec.message());
  }
  // The previous run's outputs that this one does not write again would otherwise pass for its.
  const std::set<std::string> now(manifest.entries.begin(), manifest.entries.end());
  for (const std::string& old : manifest.replacing) {
    if (now.count(old) || !stays_inside(old) || is_bookkeeping(fs::path(old).begin()->string()))
      continue;
    bool nested = false;  // inside a new entry, or holding one
    for (const std::string& e : manifest.entries)
      nested = nested || old.rfind(e + "/", 0) == 0 || e.rfind(old + "/", 0) == 0;
    if (nested) continue;
    std::error_code ignored;
    fs::remove_all(out / old, ignored);
  }
}

void mark_complete(const fs::path& out, OutputManifest& manifest) {
  fsync_folder(out);
  manifest.state = "complete";
  manifest.replacing.clear();
  manifest.staging.clear();
  manifest.files = files_of(out, manifest.entries);
  write_manifest(out, manifest);
}

// Finishes the commit of a process of this host that died while moving its files in, if the
// manifest says so and its staging folder is still there. A manifest this cannot read is left to
// the commit, which reports it.
void finish_interrupted_commit(const fs::path& out) {
  const fs::path manifest_file = out / kRunManifestName;
  if (!fs::exists(manifest_file)) return;
  const FolderLock lock(out);
  std::optional<OutputManifest> manifest;
  try {
    manifest = read_output_manifest(out);
  } catch (const InputError&) {
    return;
  }
  if (!manifest || manifest->state != "committing" || manifest->staging.empty()) return;
  const fs::path staging = out / manifest->staging;
  const std::string prefix = kStagingPrefix;
  if (manifest->staging.rfind(prefix, 0) != 0 || manifest->staging.find('/') != std::string::npos ||
      !names_dead_local_process(manifest->staging.substr(prefix.size())) ||
      !fs::is_directory(staging))
    return;
  for (const std::string& e : manifest->entries)
    if (!stays_inside(e) || is_bookkeeping(fs::path(e).begin()->string())) return;
  const HeldSignals held;
  move_entries_in(out, staging, *manifest);
  mark_complete(out, *manifest);
}

}  // namespace

void check_only_own_files(const fs::path& out, const std::optional<OutputManifest>& previous) {
  std::map<std::string, const OutputManifestFile*> known;
  if (previous)
    for (const OutputManifestFile& f : previous->files) known[f.path] = &f;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path rel = it->path().lexically_relative(out);
    if (is_bookkeeping(rel.begin()->string())) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory()) continue;
    const auto f = known.find(rel.generic_string());
    std::error_code size_error;
    const bool unchanged = f != known.end() && it->is_regular_file() &&
                           fs::file_size(it->path(), size_error) == f->second->bytes &&
                           mtime_ns(it->path()) == f->second->mtime_ns;
    if (!unchanged)
      throw InputError(out.string() + ": the folder holds " + it->path().string() + ", which " +
                       (f == known.end() ? "an earlier run did not write" : "was changed since") +
                       "; choose a new or empty folder, or remove it");
  }
}

void check_only_own_files(const fs::path& out) {
  if (fs::is_directory(out)) check_only_own_files(out, read_output_manifest(out));
}

bool stays_inside(const fs::path& relative) {
  const fs::path n = relative.lexically_normal();
  return !n.is_absolute() && !n.has_root_name() && (n.empty() || *n.begin() != "..");
}

std::optional<OutputManifest> read_output_manifest(const fs::path& out) {
  const fs::path file = out / kRunManifestName;
  if (!fs::exists(file)) return std::nullopt;
  try {
    const json j = json::parse(read_file(file));
    OutputManifest m;
    m.run = j.at("run").get<std::string>();
    m.state = j.at("state").get<std::string>();
    m.host = j.value("host", "");
    m.command = j.value("command", "");
    m.preset = j.value("preset", "");
    m.finished = j.value("finished", "");
    m.pid = j.value("pid", std::int64_t{0});
    m.entries = j.at("entries").get<std::vector<std::string>>();
    for (const json& f : j.at("files"))
      m.files.push_back({f.at("path").get<std::string>(), f.at("bytes").get<std::uintmax_t>(),
                         f.at("mtime_ns").get<std::int64_t>()});
    if (j.contains("replacing")) m.replacing = j["replacing"].get<std::vector<std::string>>();
    m.staging = j.value("staging", "");
    return m;
  } catch (const json::exception& e) {
    throw InputError(file.string() + ": not a facegraph run manifest (" + e.what() +
                     "); remove it to write here");
  }
}

OutputSet::OutputSet(fs::path out) : out_(std::move(out)), run_id_(new_run_id()) {
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_))
    throw InputError(out_.string() + ": cannot create the output folder" +
                     (ec ? ": " + ec.message() : std::string(" (a file is in the way)")));
  finish_interrupted_commit(out_);
  const std::string prefix = kStagingPrefix;
  for (fs::directory_iterator it(out_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0 && names_dead_local_process(name.substr(prefix.size()))) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
  staging_ = out_ / (prefix + unique_process_tag());
  fs::create_directory(staging_, ec);
  if (ec)
    throw InputError(staging_.string() + ": cannot create the staging folder: " + ec.message());
}

OutputSet::~OutputSet() {  // after a commit only the replaced outputs are left in it
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

fs::path OutputSet::staged(const fs::path& relative) const {
  return staging_ / relative.lexically_normal();
}

void OutputSet::commit(const std::vector<fs::path>& entry_paths,
                       const OutputCommitOptions& options) {
  const std::vector<std::string> entries = normalised_entries(out_, entry_paths);
  const FolderLock lock(out_);
  const std::optional<OutputManifest> previous = read_output_manifest(out_);
  std::set<std::string> owned;  // what earlier runs wrote here and this one may replace
  if (previous) {
    owned.insert(previous->entries.begin(), previous->entries.end());
    owned.insert(previous->replacing.begin(), previous->replacing.end());
  }
  if (options.only_own_files) check_only_own_files(out_, previous);
  for (const std::string& e : entries) {
    const fs::path target = out_ / e;
    std::error_code ec;
    if (!fs::exists(staging_ / e)) throw InputError(target.string() + ": the run did not write it");
    if (fs::is_directory(target) && !fs::is_empty(target, ec) && !owned.count(e))
      throw InputError(target.string() +
                       ": this run would replace the folder, but no earlier facegraph run wrote "
                       "it (no " +
                       std::string(kRunManifestName) +
                       " names it); move it away or choose another output path");
  }

  const HeldSignals held;
  OutputManifest manifest;
  manifest.run = run_id_;
  manifest.host = host_tag();
  manifest.pid = ::getpid();
  manifest.command = options.command;
  manifest.preset = options.preset;
  manifest.entries = entries;
  manifest.state = "committing";
  manifest.replacing.assign(owned.begin(), owned.end());
  manifest.staging = staging_.filename().string();
  manifest.finished = utc_now("%Y-%m-%dT%H:%M:%SZ");
  write_manifest(out_, manifest);

  move_entries_in(out_, staging_, manifest);
  mark_complete(out_, manifest);
}

}  // namespace fg
