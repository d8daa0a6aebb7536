#include "cli/batch_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"

extern char** environ;

namespace fg::cli {
namespace {

// posix_spawnp's argv: pointers into `argv`, null-terminated.
std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const std::string& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

// posix_spawnp reports a missing program either as its own error or as the child's exit 127.
[[noreturn]] void throw_not_started(const std::string& program, int error) {
  if (error == ENOENT)
    throw InputError(program + " not found on PATH (is it installed on this machine?)");
  throw InputError("cannot start " + program + ": " + std::strerror(error));
}

class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

}  // namespace

std::string self_executable() {
  return std::filesystem::read_symlink("/proc/self/exe").string();
}

int exit_code_of(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return 1;
}

pid_t spawn_quiet(const std::vector<std::string>& argv) {
  FileActions actions;
  posix_spawn_file_actions_addopen(actions.get(), STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> args = c_argv(argv);
  pid_t pid = 0;
  if (const int error = posix_spawnp(&pid, args[0], actions.get(), nullptr, args.data(), environ))
    throw_not_started(argv[0], error);
  return pid;
}

CommandResult run_command(const std::vector<std::string>& argv) {
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0)
    throw InputError("cannot start " + argv[0] + ": " + std::strerror(errno));
  FileActions actions;
  posix_spawn_file_actions_adddup2(actions.get(), out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(actions.get(), err_pipe[1], STDERR_FILENO);
  std::vector<char*> args = c_argv(argv);
  pid_t pid = 0;
  const int error = posix_spawnp(&pid, args[0], actions.get(), nullptr, args.data(), environ);
  close(out_pipe[1]);
  close(err_pipe[1]);
  CommandResult result;
  if (error == 0) {
    // Drain both pipes together so a chatty stderr cannot block the child on a full stdout.
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* sinks[2] = {&result.out, &result.err};
    int open_pipes = 2;
    while (open_pipes > 0) {
      if (poll(fds, 2, -1) < 0 && errno != EINTR) break;
      for (int k = 0; k < 2; ++k) {
        if (fds[k].fd < 0 || fds[k].revents == 0) continue;
        char buffer[4096];
        const ssize_t got = read(fds[k].fd, buffer, sizeof buffer);
        if (got > 0) {
          sinks[k]->append(buffer, static_cast<size_t>(got));
        } else if (got == 0 || errno != EINTR) {
          close(fds[k].fd);
          fds[k].fd = -1;
          --open_pipes;
        }
      }
    }
    for (const pollfd& f : fds)
      if (f.fd >= 0) close(f.fd);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.exit_code = exit_code_of(status);
  }
  if (error != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    throw_not_started(argv[0], error);
  }
  return result;
}

}  // namespace fg::cli
