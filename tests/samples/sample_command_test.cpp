// `facegraph sample`: runs the real program, checks what it writes, prints and returns.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/io/retarget_case.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kProgram = fs::path(FACEGRAPH_BINARY_DIR) / "cli" / "facegraph";

struct ProgramRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

ProgramRun run(const std::string& arguments) {
  ProgramRun r;
  FILE* pipe = popen((kProgram.string() + " " + arguments + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class SampleCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kProgram)) GTEST_SKIP() << kProgram << " is not built (ninja facegraph)";
    // Its own folder: CTest may run the TESTs of this file in parallel processes.
    dir_ =
        fs::path(FACEGRAPH_BINARY_DIR) / "tests" / ("samples_command_" + std::to_string(getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SampleCommand, WritesTheCaseAndSummarisesIt) {
  const ProgramRun r = run("sample --out " + (dir_ / "case").string() + " --seed 4 --frames 8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* expected : {"9132 vertices", "8890 quads", "19 shapes, 8 frames", "14 shapes",
                               "24 upper + 30 lower", "mouthPucker", "cheekPuff_L", "sample.json"})
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << " missing in\n"
                                                          << r.output;
  EXPECT_NE(r.output.find((dir_ / "case").string()), std::string::npos) << r.output;
  const fg::RetargetCase c = fg::read_case(dir_ / "case");
  EXPECT_EQ(c.source.num_frames(), 8);
  EXPECT_EQ(c.target.num_shapes(), 14);
}

TEST_F(SampleCommand, BadOptionsAndUnwritableFoldersExitWith2) {
  for (const std::string& arguments :
       {std::string("sample"), "sample --out " + dir_.string() + " --frames 0",
        "sample --out " + dir_.string() + " --frames many",
        "sample --out " + dir_.string() + " --seed -3",
        "sample --out " + dir_.string() + " --bogus"}) {
    const ProgramRun r = run(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
    EXPECT_FALSE(r.output.empty()) << arguments;
  }
  fs::create_directories(dir_);
  {
    std::FILE* f = std::fopen((dir_ / "file").c_str(), "w");
    std::fclose(f);
  }
  const ProgramRun r = run("sample --out " + (dir_ / "file" / "case").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("file/case"), std::string::npos) << r.output;
}

}  // namespace
