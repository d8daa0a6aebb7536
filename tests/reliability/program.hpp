// Test helpers of tests/reliability: run the real `facegraph` program (exit code and output),
// start it in the background to kill it, and snapshot a folder's files.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/atomic_file.hpp"

extern char** environ;

namespace fg::testing {

inline const std::filesystem::path kProgram = FACEGRAPH_PROGRAM;

struct ProgramResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out;     // stdout
  std::string err;     // stderr
};

// Starts `kProgram args...` with stdout and stderr going to the given files (or /dev/null) and
// `env` ("NAME=VALUE") added to this process's environment; returns its pid.
inline pid_t start_program(const std::vector<std::string>& args, const std::string& out_file = "",
                           const std::string& err_file = "",
                           const std::vector<std::string>& env = {}) {
  std::vector<std::string> argv_text = {kProgram.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e) env_text.emplace_back(*e);
  env_text.insert(env_text.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (std::string& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const auto redirect = [&](int fd, const std::string& file) {
    posix_spawn_file_actions_addopen(&actions, fd, file.empty() ? "/dev/null" : file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  };
  redirect(STDOUT_FILENO, out_file);
  redirect(STDERR_FILENO, err_file);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + kProgram.string());
  return pid;
}

// Waits for `pid`; its exit code, or -1 if a signal ended it.
inline int wait_program(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs the program to the end; `scratch` holds its output files.
inline ProgramResult run_program(const std::vector<std::string>& args,
                                 const std::filesystem::path& scratch,
                                 const std::vector<std::string>& env = {}) {
  const std::filesystem::path out = scratch / "program.stdout";
  const std::filesystem::path err = scratch / "program.stderr";
  ProgramResult result;
  result.exit_code = wait_program(start_program(args, out.string(), err.string(), env));
  result.out = read_file(out);
  result.err = read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

// Every regular file under `folder` (relative path -> bytes).
inline std::map<std::string, std::string> snapshot(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  if (!std::filesystem::exists(folder)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder))
    if (entry.is_regular_file())
      files[std::filesystem::relative(entry.path(), folder).string()] = read_file(entry.path());
  return files;
}

// True for the atomic writer's temporary names ("<final>.tmp-<host>-<pid>-<n>",
// core/io/atomic_file.cpp) and what lies in a run's staging folder
// (".facegraph-stage-<host>-<pid>-<n>/", core/io/output_set.cpp); `name` is a file name or a path
// relative to the output folder.
inline bool is_temporary_name(const std::string& name) {
  return name.find(".tmp-") != std::string::npos || name.rfind(".facegraph-stage-", 0) == 0;
}

}  // namespace fg::testing
