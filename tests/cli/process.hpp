// Test helpers for tests/cli: run a program to completion with captured output, start a daemon
// in the background, and the path of the `facegraph` binary under test.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/temp_folder.hpp"

extern char** environ;

namespace fg::testing {

inline std::string facegraph_binary() {
  return (std::filesystem::path(FACEGRAPH_BINARY_DIR) / "cli" / "facegraph").string();
}

struct ProcessResult {
  int exit_code = -1;  // exit status, or 128 + signal
  std::string out, err;
};

// The environment of this process with `overrides` applied (NAME → value).
inline std::vector<std::string> environment_with(
    const std::map<std::string, std::string>& overrides) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    if (!overrides.count(entry.substr(0, entry.find('=')))) env.push_back(entry);
  }
  for (const auto& [name, value] : overrides) env.push_back(name + "=" + value);
  return env;
}

inline std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Starts argv (argv[0] searched on PATH) with stdout and stderr appended to `log`; -1 if it
// cannot be started.
inline pid_t start_process(std::vector<std::string> argv, const std::filesystem::path& log,
                           const std::map<std::string, std::string>& env = {}) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> envs = environment_with(env);
  std::vector<char*> args = c_strings(argv), envp = c_strings(envs);
  pid_t pid = -1;
  if (posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data()) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

inline int wait_exit_code(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Runs argv to completion; stdout and stderr go through files in the system temp folder.
inline ProcessResult run_process(const std::vector<std::string>& argv,
                                 const std::map<std::string, std::string>& env = {}) {
  static int counter = 0;
  const std::filesystem::path base =
      std::filesystem::temp_directory_path() /
      ("facegraph-run-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  const std::filesystem::path out = base.string() + ".out", err = base.string() + ".err";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> args_copy = argv, envs = environment_with(env);
  std::vector<char*> args = c_strings(args_copy), envp = c_strings(envs);
  pid_t pid = -1;
  ProcessResult result;
  if (posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data()) == 0)
    result.exit_code = wait_exit_code(pid);
  posix_spawn_file_actions_destroy(&actions);
  result.out = read_text(out);
  result.err = read_text(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

// True once `pid` (a child of ours) has exited and been reaped within `timeout`.
inline bool reap_within(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    const pid_t got = waitpid(pid, &status, WNOHANG);
    if (got == pid || (got < 0 && errno == ECHILD)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// SIGTERM, then SIGKILL after `grace`; returns true if SIGTERM was enough.
inline bool stop_process(pid_t pid, std::chrono::milliseconds grace) {
  if (pid <= 0) return true;
  kill(pid, SIGTERM);
  if (reap_within(pid, grace)) return true;
  kill(pid, SIGKILL);
  reap_within(pid, std::chrono::seconds(5));
  return false;
}

// The command line of `pid`, arguments separated by spaces ("" once it is gone).
inline std::string command_line(pid_t pid) {
  std::string cmdline = read_text("/proc/" + std::to_string(pid) + "/cmdline");
  for (char& c : cmdline)
    if (c == '\0') c = ' ';
  return cmdline;
}

// Pids of the processes other than this one for which `match(pid)` holds.
template <class Match>
std::vector<pid_t> processes_where(Match match) {
  std::vector<pid_t> pids;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    if (pid != getpid() && match(pid)) pids.push_back(pid);
  }
  return pids;
}

inline std::vector<pid_t> processes_mentioning(const std::string& text) {
  return processes_where(
      [&](pid_t pid) { return command_line(pid).find(text) != std::string::npos; });
}

inline std::vector<pid_t> processes_named(const std::string& comm) {
  return processes_where([&](pid_t pid) {
    return read_text("/proc/" + std::to_string(pid) + "/comm") == comm + "\n";
  });
}

}  // namespace fg::testing
