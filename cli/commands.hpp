// Each `facegraph` subcommand lives in its own translation unit (CLI11 is heavy) and registers
// itself on the application here. A command's callback throws; main() maps exceptions to exit
// codes: 0 done, 1 evaluation failed, 2 bad command line or input file.
#pragma once

namespace CLI {
class App;
}

namespace fg::cli {

void add_sample_command(CLI::App& app);
void add_retarget_command(CLI::App& app);
void add_graph_commands(CLI::App& app);  // run, validate, nodes
void add_batch_command(CLI::App& app);   // batch (docs/farm.md)

// Thrown by a command that has printed its own message: main() returns `code`.
struct ExitCode {
  int code = 1;
};

}  // namespace fg::cli
