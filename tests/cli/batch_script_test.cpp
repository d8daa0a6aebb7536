// batch.sbatch with hostile names: the manifest sits in a folder whose name holds shell syntax,
// quotes, '#', '%' and spaces, and the shots have names with directives and shell syntax in them
// (the manifest itself refuses a line break in a shot name).
// `facegraph batch --engine slurm` submits through a stand-in `sbatch` on PATH that only answers
// a job id; the test then reads the script as sbatch does (directives until the first command,
// each split like src/sbatch/opt.c's _get_argument) and runs it through bash as Slurm would
// (SLURM_ARRAY_TASK_ID=0): the #SBATCH block must be contiguous, its values the real paths, the
// shot must run and no injected command may have. A folder name with a line break or another
// control character is refused before anything is written.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <sstream>

#include "tests/cli/batch_case.hpp"

namespace fg::testing {
namespace {

namespace fs = std::filesystem;

// A stand-in sbatch: prints a job id, like `sbatch --parsable`.
fs::path fake_sbatch(const fs::path& dir) {
  const fs::path bin = dir / "bin";
  write_text(bin / "sbatch", "#!/bin/sh\necho 4242\n");
  ::chmod((bin / "sbatch").c_str(), 0755);
  return bin;
}

// One #SBATCH line's arguments, split as sbatch splits them: whitespace separates, a backslash
// makes the next character literal, '...' and "..." group, an unescaped '#' ends the line.
std::vector<std::string> directive_arguments(const std::string& line) {
  std::vector<std::string> args;
  std::string current;
  bool escaped = false, have = false;
  char quote = 0;
  for (const char c : line) {
    if (escaped) {
      current += c;
      escaped = false;
    } else if (c == '\\') {
      escaped = have = true;
    } else if (quote) {
      if (c == quote)
        quote = 0;
      else
        current += c;
    } else if (c == '"' || c == '\'') {
      quote = c;
      have = true;
    } else if (c == '#') {
      break;
    } else if (c == ' ' || c == '\t') {
      if (have) args.push_back(current);
      current.clear();
      have = false;
    } else {
      current += c;
      have = true;
    }
  }
  if (have) args.push_back(current);
  return args;
}

struct Script {
  std::vector<std::string> lines;
  std::vector<std::string> directives;  // the arguments of every #SBATCH line sbatch reads
  size_t directive_lines = 0;           // #SBATCH lines anywhere in the file
};

Script read_script(const fs::path& file) {
  Script s;
  std::istringstream in(read_text(file));
  bool block = true;
  for (std::string line; std::getline(in, line);) {
    s.lines.push_back(line);
    const bool directive = line.rfind("#SBATCH", 0) == 0;
    s.directive_lines += directive;
    // sbatch stops at the first line that is neither blank nor a comment.
    if (line.find_first_not_of(" \t") != std::string::npos && line[0] != '#') block = false;
    if (block && directive)
      for (const std::string& a : directive_arguments(line.substr(7))) s.directives.push_back(a);
  }
  return s;
}

TEST(BatchScript, HostileNamesKeepTheSbatchBlockWholeAndRunNothingInjected) {
  TempFolder tmp;
  const fs::path dir = tmp / "seq 010 $(touch PWNED1) `touch PWNED2`; 'q' \"d\" #c %j \\x";
  make_sample(dir);
  write_text(dir / "shots.csv",
             std::string(kManifestHeader) +
                 shot_row("\"sh 010 #SBATCH --wrap=touch PWNED3; `touch PWNED4`\"", "shots/a", "") +
                 shot_row("\"$(touch PWNED5)\"", "shots/b", ""));
  const fs::path bin = fake_sbatch(tmp.path());
  const std::string path = bin.string() + ":" + std::getenv("PATH");
  const ProcessResult submitted =
      run_batch(dir / "shots.csv",
                {"--engine", "slurm", "--partition", "anim farm", "--sbatch-arg=--comment=a#b"},
                {{"PATH", path}});
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;

  const fs::path batch_dir = dir / "shots.batch";
  const Script script = read_script(batch_dir / "batch.sbatch");
  ASSERT_GE(script.lines.size(), 3u);
  EXPECT_EQ(script.lines[0], "#!/bin/bash");
  EXPECT_EQ(script.directive_lines, 6u) << "every #SBATCH line must come before the first command";
  const std::vector<std::string> expected = {
      "--job-name=facegraph-shots",
      "--array=0-1",
      "--output=" + (batch_dir / "logs").string() + "/task-%a.out",  // a literal % is %%, below
      "--chdir=" + batch_dir.string(),
      "--partition=anim farm",
      "--comment=a"};
  std::vector<std::string> got = script.directives;
  for (std::string& d : got)  // sbatch turns %% into % in file-name patterns
    for (size_t at = d.find("%%"); d.rfind("--output=", 0) == 0 && at != std::string::npos;
         at = d.find("%%", at + 1))
      d.erase(at, 1);
  EXPECT_EQ(got, expected);

  // Slurm runs the script with bash in --chdir: the shot runs, nothing injected does.
  const ProcessResult task =
      run_process({"/bin/bash", (batch_dir / "batch.sbatch").string()},
                  {{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_CPUS_PER_TASK", "1"}});
  EXPECT_EQ(task.exit_code, 0) << task.err;
  expect_shot_done(dir / "shots" / "a", "local");
  for (const fs::path& folder : {tmp.path(), dir, batch_dir, fs::current_path()})
    for (int i = 1; i <= 5; ++i)
      EXPECT_FALSE(fs::exists(folder / ("PWNED" + std::to_string(i))))
          << "an injected command ran in " << folder;
}

TEST(BatchScript, ControlCharactersInAFolderNameAreRefused) {
  TempFolder tmp;
  const fs::path bin = fake_sbatch(tmp.path());
  const std::string path = bin.string() + ":" + std::getenv("PATH");
  for (const std::string& name : {std::string("seq\n#SBATCH --wrap=touch PWNED\ntouch PWNED"),
                                  std::string("seq\r010"), std::string("seq\x1b[2J")}) {
    const fs::path dir = tmp / name;
    make_sample(dir);
    write_text(dir / "shots.csv", std::string(kManifestHeader) + shot_row("sh010", "shots/a", ""));
    const ProcessResult r = run_batch(dir / "shots.csv", {"--engine", "slurm"}, {{"PATH", path}});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("' holds a control character, which cannot be written into the #SBATCH "
                         "and comment lines of batch.sbatch"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "the message shows it escaped: " << r.err;
    EXPECT_FALSE(fs::exists(dir / "shots.batch" / "batch.sbatch"));
  }
  const fs::path plain = tmp / "plain";
  make_sample(plain);
  write_text(plain / "shots.csv", std::string(kManifestHeader) + shot_row("sh010", "shots/a", ""));
  const ProcessResult r =
      run_batch(plain / "shots.csv", {"--engine", "slurm", "--partition", "anim\n#SBATCH --wrap=x"},
                {{"PATH", path}});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--partition 'anim\\n#SBATCH --wrap=x' holds a control character"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(plain / "shots.batch" / "batch.sbatch"));
}

}  // namespace
}  // namespace fg::testing
