// Child processes for `facegraph batch`: the shots it runs locally and the Slurm commands
// (sbatch, squeue) it calls. POSIX spawn, no shell, so no argument is ever re-parsed.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace fg::cli {

// The absolute path of the running `facegraph` binary (/proc/self/exe).
std::string self_executable();

// Starts argv[0] (searched on PATH) with stdout sent to /dev/null (stderr kept) and returns its
// pid. Throws InputError naming the program if it cannot be started.
pid_t spawn_quiet(const std::vector<std::string>& argv);

struct CommandResult {
  int exit_code = 0;  // the exit status, or 128 + signal
  std::string out;    // everything written on stdout
  std::string err;    // everything written on stderr
};

// Runs argv[0] (searched on PATH) to completion, capturing stdout and stderr. Throws InputError
// "NAME not found on PATH" if the program does not exist.
CommandResult run_command(const std::vector<std::string>& argv);

// The exit code of a waitpid() status: the exit status, or 128 + the signal number.
int exit_code_of(int wait_status);

}  // namespace fg::cli
