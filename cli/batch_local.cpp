#include "cli/batch_local.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <thread>

#include "cli/batch_process.hpp"

namespace fg::cli {
namespace {

volatile std::sig_atomic_t stop_requested = 0;

extern "C" void request_stop(int) {
  stop_requested = 1;
}

// SIGINT and SIGTERM set a flag while the batch runs; the previous handlers come back after.
class StopOnSignals {
 public:
  StopOnSignals() {
    stop_requested = 0;
    struct sigaction action {};
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopOnSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::vector<std::string> task_command(const BatchManifest& manifest, size_t index, int threads,
                                      bool force) {
  std::vector<std::string> argv = {self_executable(),
                                   "batch",
                                   manifest.graph_file.string(),
                                   "--manifest",
                                   manifest.manifest_file.string(),
                                   "--task",
                                   std::to_string(index),
                                   "--threads",
                                   std::to_string(threads)};
  if (force) argv.push_back("--force");
  for (const std::string& allowed : manifest.allow_paths)
    argv.insert(argv.end(), {"--allow-path", allowed});
  return argv;
}

}  // namespace

std::vector<ShotOutcome> run_local(const BatchManifest& manifest, const LocalOptions& options,
                                   bool& interrupted) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const size_t jobs = static_cast<size_t>(options.jobs > 0 ? options.jobs : cores);
  const int threads =
      options.threads > 0 ? options.threads : std::max(1, cores / static_cast<int>(jobs));
  const size_t count = manifest.shots.size();
  std::vector<ShotOutcome> outcomes(count);
  std::vector<bool> started(count, false);
  std::map<pid_t, size_t> running;
  size_t next = 0, finished = 0;
  bool stopping = false;
  StopOnSignals signals;

  while ((next < count && !stopping) || !running.empty()) {
    if (stop_requested && !stopping) {
      stopping = true;
      std::cerr << "facegraph batch: stopping " << running.size() << " running shot(s)\n";
      for (const auto& [pid, index] : running) kill(pid, SIGTERM);
    }
    while (!stopping && next < count && running.size() < jobs) {
      try {
        running[spawn_quiet(task_command(manifest, next, threads, options.force))] = next;
      } catch (const std::exception& e) {
        outcomes[next] = {manifest.shots[next].name, manifest.shots[next].out, "failed", -1,
                          e.what()};
        ++finished;
      }
      started[next++] = true;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (pid < 0) break;  // no children left (cannot happen while `running` is not empty)
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t index = it->second;
    running.erase(it);
    const BatchShot& shot = manifest.shots[index];
    const int code = exit_code_of(status);
    ShotOutcome outcome = outcome_of(shot, read_shot_record(shot.out));
    if (code != 0 && stopping) {
      outcome.status = "cancelled";
      outcome.note = "stopped by a signal";
    } else if (code != 0 && outcome.status != "failed") {
      // The task died before it could write its record (e.g. killed); an older record is stale.
      outcome = outcome_of(shot, std::nullopt);
      outcome.note = "exit " + std::to_string(code) + "; " + outcome.note;
    }
    ++finished;
    char seconds[32] = "";
    if (outcome.seconds >= 0) std::snprintf(seconds, sizeof seconds, " %.1f s", outcome.seconds);
    std::cerr << "facegraph batch: [" << finished << "/" << count << "] " << shot.name << " "
              << outcome.status << seconds << "\n";
    outcomes[index] = std::move(outcome);
  }
  for (size_t i = 0; i < count; ++i)
    if (!started[i])
      outcomes[i] = {manifest.shots[i].name, manifest.shots[i].out, "cancelled", -1, "not started"};
  interrupted = stopping;
  return outcomes;
}

}  // namespace fg::cli
