// facegraph: the headless program. Subcommands are registered from cli/command_*.cpp.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "core/blas_threads.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  fg::keep_blas_on_calling_thread();
  CLI::App app{"facegraph: facial retargeting with supplemental blendshapes (Kim et al. 2011)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "facegraph 0.1.0");
  fg::cli::add_sample_command(app);
  fg::cli::add_retarget_command(app);
  fg::cli::add_graph_commands(app);
  fg::cli::add_batch_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const fg::cli::ExitCode& e) {
    return e.code;
  } catch (const fg::InputError& e) {
    std::cerr << "facegraph: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "facegraph: failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
