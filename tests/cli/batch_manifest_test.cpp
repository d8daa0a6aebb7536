// `facegraph batch` refuses a bad manifest before running anything: exit code 2 and a message
// naming the manifest's file:line and the column.
#include <gtest/gtest.h>

#include <initializer_list>

#include "tests/cli/batch_case.hpp"

namespace fg::testing {
namespace {

// Writes MANIFEST with `text`, runs the batch and expects exit 2 with every `parts` in stderr.
void expect_manifest_error(const std::string& text, std::initializer_list<std::string> parts) {
  TempFolder dir;
  write_text(dir / "shots.csv", text);
  const ProcessResult r = run_batch(dir / "shots.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const std::string& part : parts)
    EXPECT_NE(r.err.find(part), std::string::npos) << "stderr: " << r.err << "\nmissing: " << part;
  EXPECT_EQ(r.out, "");  // nothing ran, so no summary
  EXPECT_FALSE(std::filesystem::exists(dir / "a")) << "a shot ran despite the bad manifest";
}

TEST(BatchManifest, UnknownColumnIsNamedWithTheExposedParameters) {
  expect_manifest_error("shot,out,lambda\na,a,1\n",
                        {"shots.csv:1", "column 'lambda'", "exposes no such parameter",
                         "tps_lambda", "source_neutral", "temporal"});
}

TEST(BatchManifest, ShotAndOutColumnsAreRequired) {
  expect_manifest_error("shot,l2\na,1\n", {"shots.csv:1", "no 'out' column"});
  expect_manifest_error("out,l2\na,1\n", {"shots.csv:1", "no 'shot' column"});
}

TEST(BatchManifest, DuplicatedAndUnnamedColumns) {
  expect_manifest_error("shot,out,l2,l2\na,a,1,2\n", {"shots.csv:1", "column 'l2' appears twice"});
  expect_manifest_error("shot,out,,l2\na,a,1,2\n", {"shots.csv:1", "a column has no name"});
}

TEST(BatchManifest, FieldCountNamesTheLineAfterCommentsAndBlankLines) {
  expect_manifest_error("# shots of sequence 010\nshot,out,l2\n\na,a,1,extra\n",
                        {"shots.csv:4", "4 fields where the header has 3"});
}

TEST(BatchManifest, EmptyOrDuplicatedShotAndOut) {
  expect_manifest_error("shot,out,l2\n,a,1\n", {"shots.csv:2", "column 'shot' is empty"});
  expect_manifest_error("shot,out,l2\na,,1\n", {"shots.csv:2", "column 'out' is empty"});
  expect_manifest_error("shot,out,l2\na/b,a,1\n", {"shots.csv:2", "column 'shot'", "'/'"});
  expect_manifest_error("shot,out,l2\nsh1,x,1\nsh1,y,1\n",
                        {"shots.csv:3", "column 'shot'", "'sh1' is already the shot of line 2"});
  expect_manifest_error("shot,out,l2\nsh1,x,1\nsh2,./x/,1\n",
                        {"shots.csv:3", "column 'out'", "already the output folder of line 2"});
}

TEST(BatchManifest, ValueThatTheParameterRejectsNamesLineAndColumn) {
  expect_manifest_error("shot,out,l2\nsh1,x,abc\n", {"shots.csv:2", "column 'l2'", "abc"});
  expect_manifest_error("shot,out,temporal\nsh1,x,-5\n", {"shots.csv:2", "column 'temporal'"});
}

TEST(BatchManifest, MissingInputFileResolvedAgainstTheManifestFolder) {
  TempFolder dir;
  make_sample(dir.path());
  write_text(dir / "shots.csv", std::string(kManifestHeader) + shot_row("sh1", "x", "0") +
                                    shot_row("sh2", "y", "0", "cases/missing_rig"));
  const ProcessResult r = run_batch(dir / "shots.csv");
  EXPECT_EQ(r.exit_code, 2);
  for (const std::string& part :
       {std::string("shots.csv:3"), std::string("shot 'sh2'"), std::string("target_rig"),
        (dir / "cases" / "missing_rig").string()})
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err << "\nmissing: " << part;
  EXPECT_FALSE(std::filesystem::exists(dir / "x")) << "shot sh1 ran despite the bad row 3";
}

TEST(BatchManifest, QuotingErrors) {
  expect_manifest_error("shot,out,l2\n\"sh1,x,1\n", {"shots.csv:2", "unterminated quoted field"});
  expect_manifest_error("shot,out,l2\n\"sh1\"x,x,1\n",
                        {"shots.csv:2", "text after the closing quote of field 1"});
}

TEST(BatchManifest, QuotedFieldsMayHoldCommasQuotesAndLineBreaks) {
  // Line 2's quoted path spans two lines, so the short row is on line 4; CRLF is accepted.
  expect_manifest_error("shot,out,l2\r\n\"sh \"\"1\"\", a\",\"out\nfolder\",1\r\nsh2,x\r\n",
                        {"shots.csv:4", "2 fields where the header has 3"});
  // The quoted name reads back as the plain one: "" is a quote, the comma is text.
  expect_manifest_error("shot,out,l2\nsh \"1\" a,x,1\n\"sh \"\"1\"\" a\" , y ,1\n",
                        {"shots.csv:3", "'sh \"1\" a' is already the shot of line 2"});
}

TEST(BatchManifest, EmptyManifestsAndMissingOptions) {
  expect_manifest_error("", {"shots.csv", "empty manifest"});
  expect_manifest_error("# only a comment\nshot,out\n", {"shots.csv", "no shot rows"});
  const ProcessResult r = run_process({facegraph_binary(), "batch", base_preset().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--manifest"), std::string::npos) << r.err;
}

TEST(BatchStatus, FolderWithoutABatchIsAnError) {
  TempFolder dir;
  const ProcessResult r =
      run_process({facegraph_binary(), "batch", "--status", dir.path().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no batch-state.json"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fg::testing

namespace fg::testing {
namespace {

TEST(BatchOptions, EngineOptionsAreCheckedAgainstTheEngine) {
  TempFolder dir;
  write_text(dir / "shots.csv", "shot,out\na,a\n");
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--partition", "anim"}, "--partition applies to --engine slurm only"},
           {{"--wait"}, "--wait applies to --engine slurm only"},
           {{"--engine", "slurm", "--jobs", "3"}, "--jobs applies to --engine local only"},
           {{"--engine", "pbs"}, "--engine"}}) {
    const ProcessResult r = run_batch(dir / "shots.csv", args);
    EXPECT_EQ(r.exit_code, 2) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "a"));
}

}  // namespace
}  // namespace fg::testing
