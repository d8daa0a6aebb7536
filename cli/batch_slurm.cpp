#include "cli/batch_slurm.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cli/batch_process.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;

// Single quotes for bash; a quote inside becomes '\''.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

// sbatch's own message, with what the option behind it was.
[[noreturn]] void throw_sbatch_error(const CommandResult& r, const SlurmOptions& o) {
  const std::string said = r.err.empty() ? r.out : r.err;
  const auto mentions = [&](const char* text) { return said.find(text) != std::string::npos; };
  std::string message = "sbatch failed (exit " + std::to_string(r.exit_code) + "): " + said;
  while (!message.empty() && message.back() == '\n') message.pop_back();
  if (mentions("nvalid partition"))
    throw InputError("--partition " + o.partition +
                     ": the cluster has no such partition (`sinfo -s` lists them); " + message);
  if (mentions("nvalid time limit") || mentions("nvalid --time"))
    throw InputError("--time " + o.time + ": Slurm rejects this time limit (e.g. 30, 2:00:00, " +
                     "1-00:00:00); " + message);
  if (mentions("emory") && !o.mem.empty()) throw InputError("--mem " + o.mem + ": " + message);
  if (mentions("establish a configuration source"))
    throw std::runtime_error(message + " (this machine has no Slurm configuration: set " +
                             "SLURM_CONF or install /etc/slurm/slurm.conf)");
  if (mentions("nable to contact slurm controller") || mentions("onnection refused"))
    throw std::runtime_error(message + " (is slurmctld up? SLURM_CONF=" +
                             (std::getenv("SLURM_CONF") ? std::getenv("SLURM_CONF") : "default") +
                             ")");
  throw std::runtime_error(message);
}

// `text` with control characters shown as \n, \r, \t or \xHH, for a message.
std::string visible(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else
      out += c;
  }
  return out;
}

// Text for a comment or #SBATCH line of the script. sbatch reads directives only up to the first
// command, so a line break (or any control character: CR, form feed, ...) would end the #SBATCH
// block and make the rest of the name a shell command. Shell quoting cannot help there: refused.
const std::string& line_text(const std::string& text, const std::string& what) {
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      throw InputError(what + " '" + visible(text) +
                       "' holds a control character, which cannot be written into the #SBATCH "
                       "and comment lines of batch.sbatch (a line break would end the #SBATCH "
                       "block and run the rest as a command); rename it");
  }
  return text;
}

// An #SBATCH option's value. sbatch splits a directive line at whitespace, takes quotes as
// grouping and an unescaped '#' as the start of a comment; a backslash makes the next character
// literal (src/sbatch/opt.c, _get_argument), so each of those is escaped. `pattern`: a file name
// where sbatch expands %j, %a, ...: a literal % is %%.
std::string directive_value(const std::string& value, const std::string& what,
                            bool pattern = false) {
  std::string out;
  for (const char c : line_text(value, what)) {
    if (c == ' ' || c == '\\' || c == '"' || c == '\'' || c == '#') out += '\\';
    out += c;
    if (pattern && c == '%') out += '%';
  }
  return out;
}

}  // namespace

std::string sbatch_script(const BatchManifest& manifest, const SlurmOptions& o,
                          const std::string& binary) {
  const fs::path dir = fs::absolute(o.batch_dir).lexically_normal();
  const size_t count = manifest.shots.size();
  const std::string manifest_path = manifest.manifest_file.string();
  const std::string manifest_what = "the manifest path";
  const std::string dir_what = "the batch folder (--batch-dir)";
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# facegraph batch: one array task per shot of " << line_text(manifest_path, manifest_what)
    << "\n"
    << "# Task N runs row N (0-based) of the manifest; its log and record are in the row's out\n"
    << "# folder, this task's own output in logs/task-N.out.\n"
    << "#SBATCH --job-name="
    << directive_value("facegraph-" + manifest.manifest_file.stem().string(), manifest_what) << "\n"
    << "#SBATCH --array=0-" << count - 1;
  if (o.max_parallel > 0) s << "%" << o.max_parallel;
  s << "\n#SBATCH --output=" << directive_value((dir / "logs").string(), dir_what, /*pattern=*/true)
    << "/task-%a.out\n"
    << "#SBATCH --chdir=" << directive_value(dir.string(), dir_what) << "\n";
  if (o.threads > 0) s << "#SBATCH --cpus-per-task=" << o.threads << "\n";
  if (!o.partition.empty())
    s << "#SBATCH --partition=" << directive_value(o.partition, "--partition") << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << directive_value(o.time, "--time") << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << directive_value(o.mem, "--mem") << "\n";
  for (const std::string& arg : o.sbatch_args)
    s << "#SBATCH " << line_text(arg, "--sbatch-arg") << "\n";
  s << "set -euo pipefail\n"
    << "exec " << shell_quote(binary) << " batch " << shell_quote(manifest.graph_file.string())
    << " \\\n  --manifest " << shell_quote(manifest.manifest_file.string())
    << " \\\n  --task \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-1}\""
    << (o.force ? " --force" : "");
  for (const std::string& allowed : manifest.allow_paths)
    s << " --allow-path " << shell_quote(fs::absolute(allowed).lexically_normal().string());
  s << "\n";
  return s.str();
}

BatchState submit_slurm(const BatchManifest& manifest, const SlurmOptions& o) {
  const fs::path dir = fs::absolute(o.batch_dir).lexically_normal();
  fs::create_directories(dir / "logs");
  const fs::path script = dir / "batch.sbatch";
  write_file_atomically(script, sbatch_script(manifest, o, self_executable()));
  const CommandResult r = run_command({"sbatch", "--parsable", script.string()});
  if (r.exit_code != 0) throw_sbatch_error(r, o);
  // --parsable prints "JOBID" or "JOBID;CLUSTER".
  std::string job = first_line(r.out);
  job = job.substr(0, job.find(';'));
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch printed no job id: " + r.out + r.err);
  BatchState state = make_batch_state(manifest, "slurm", job);
  write_batch_state(dir, state);
  return state;
}

std::map<size_t, std::string> queued_tasks(const std::string& job) {
  // -r lists every array task on its own line: "INDEX STATE"; a pending range shows as its
  // tasks too. %K is the array index.
  const CommandResult r = run_command({"squeue", "-h", "-r", "-j", job, "-o", "%K %t"});
  std::map<size_t, std::string> tasks;
  if (r.exit_code != 0) {
    // The controller forgets finished jobs after MinJobAge: then the job is simply not queued.
    if (r.err.find("nvalid job id") != std::string::npos) return tasks;
    throw std::runtime_error("squeue -j " + job + " failed (exit " + std::to_string(r.exit_code) +
                             "): " + r.err);
  }
  std::istringstream lines(r.out);
  std::string index, state;
  while (lines >> index >> state)
    if (index.find_first_not_of("0123456789") == std::string::npos)
      tasks[std::stoul(index)] = state;
  return tasks;
}

std::string accounted_state(const std::string& job, size_t index) {
  try {
    const CommandResult r =
        run_command({"sacct", "-n", "-P", "-X", "-j", job + "_" + std::to_string(index), "-o",
                     "State,ExitCode"});
    std::string line = first_line(r.out);
    if (r.exit_code != 0 || line.empty()) return "";
    for (char& c : line)
      if (c == '|') c = ' ';
    return line;
  } catch (const InputError&) {
    return "";  // no sacct on this machine
  }
}

std::vector<ShotOutcome> wait_slurm(const BatchState& state, const fs::path& dir) {
  std::string last;
  for (;;) {
    const std::map<size_t, std::string> queued = queued_tasks(state.job);
    if (queued.empty()) break;
    size_t pending = 0;
    for (const auto& [index, code] : queued) pending += code == "PD";
    const std::string line = "facegraph batch: job " + state.job + ": " +
                             std::to_string(queued.size() - pending) + " running, " +
                             std::to_string(pending) + " pending, " +
                             std::to_string(state.shots.size() - queued.size()) + " finished";
    if (line != last) std::cerr << line << "\n";
    last = line;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  return batch_outcomes(state, dir);
}

}  // namespace fg::cli
