// `facegraph batch --engine local`: real `facegraph` processes over a procedural sample, a
// failing shot among good ones, the summary and exit code, skipping up-to-date shots, re-running
// changed ones, --force, and SIGTERM stopping the running shots.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "tests/cli/batch_case.hpp"

namespace fg::testing {
namespace {

namespace fs = std::filesystem;

// The summary row of `shot` (the line starting with it), or "".
std::string summary_row(const std::string& summary, const std::string& shot) {
  size_t at = 0;
  while (at < summary.size()) {
    const size_t end = std::min(summary.find('\n', at), summary.size());
    const std::string line = summary.substr(at, end - at);
    if (line.rfind(shot + " ", 0) == 0) return line;
    at = end + 1;
  }
  return "";
}

TEST(BatchLocal, EveryShotRunsAndAFailedShotDoesNotStopTheOthers) {
  TempFolder dir;
  make_sample(dir.path());
  fs::create_directories(dir / "empty_rig");
  write_text(dir / "shots.csv", std::string(kManifestHeader) +
                                    shot_row("sh010", "shots/sh010", "1e-6") +
                                    shot_row("\"sh,020\"", "\"shots/sh 020\"", "0.01") +
                                    shot_row("sh030", "shots/sh030", "1e-6", "empty_rig") +
                                    shot_row("sh040", "shots/sh040", "0.1"));
  const ProcessResult r = run_batch(dir / "shots.csv", {"--jobs", "2"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("4 shots: 3 done, 1 failed"), std::string::npos) << r.out;
  for (const char* shot : {"sh010", "sh,020", "sh040"}) {
    const std::string row = summary_row(r.out, shot);
    EXPECT_NE(row.find(" done "), std::string::npos) << r.out;
    EXPECT_NE(row.find(" 6 "), std::string::npos) << "frames column: " << row;
  }
  const std::string failed = summary_row(r.out, "sh030");
  EXPECT_NE(failed.find(" failed "), std::string::npos) << r.out;
  EXPECT_NE(failed.find((dir / "shots/sh030/facegraph.log").string()), std::string::npos) << failed;

  expect_shot_done(dir / "shots/sh010");
  expect_shot_done(dir / "shots/sh 020");
  expect_shot_done(dir / "shots/sh040");
  const nlohmann::json record = read_json(dir / "shots/sh030/batch.json");
  EXPECT_EQ(record["status"], "failed");
  EXPECT_EQ(record["exit_code"], 1);
  EXPECT_EQ(record["key"], "");
  EXPECT_NE(read_text(dir / "shots/sh030/facegraph.log").find("TargetRig"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "shots/sh030/report.json"));
  // Different parameters, different results: the manifest really reached each run.
  EXPECT_NE(read_text(dir / "shots/sh010/weights.csv"), read_text(dir / "shots/sh040/weights.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir / "shots.batch" / "batch-state.json"));
}

TEST(BatchLocal, UpToDateShotsAreSkippedChangedOnesRerunAndForceRunsAll) {
  TempFolder dir;
  make_sample(dir.path());
  fs::copy_file(dir / "sample/regions.json", dir / "regions_b.json");
  const auto manifest = [&](const std::string& l2_a) {
    write_text(dir / "shots.csv",
               std::string(kManifestHeader) + shot_row("a", "out/a", l2_a) +
                   shot_row("b", "out/b", "1e-6", "sample/target", "regions_b.json"));
  };
  const auto statuses = [&](const std::vector<std::string>& args = {}) {
    const ProcessResult r = run_batch(dir / "shots.csv", args);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    std::string a = summary_row(r.out, "a"), b = summary_row(r.out, "b");
    const auto status = [](const std::string& row) {
      return row.find(" done ") != std::string::npos      ? std::string("done")
             : row.find(" skipped ") != std::string::npos ? std::string("skipped")
                                                          : "? " + row;
    };
    return status(a) + "," + status(b);
  };
  manifest("1e-6");
  EXPECT_EQ(statuses(), "done,done");
  const auto written = fs::last_write_time(dir / "out/a/report.json");
  const ProcessResult again = run_batch(dir / "shots.csv");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.out.find("skipped        -"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("(up to date)"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("2 shots: 2 skipped"), std::string::npos) << again.out;
  EXPECT_EQ(fs::last_write_time(dir / "out/a/report.json"), written);

  // An input file only shot b reads changes: b runs again, a stays skipped.
  std::ofstream(dir / "regions_b.json", std::ios::app) << "\n";
  EXPECT_EQ(statuses(), "skipped,done");
  EXPECT_EQ(statuses(), "skipped,skipped");
  // A parameter of a changes in the manifest.
  manifest("0.5");
  EXPECT_EQ(statuses(), "done,skipped");
  EXPECT_EQ(statuses({"--force"}), "done,done");
  expect_shot_done(dir / "out/a");
  expect_shot_done(dir / "out/b");
}

TEST(BatchLocal, SigtermStopsTheRunningShotsAndStartsNoMore) {
  TempFolder dir;
  make_sample(dir.path());
  write_text(dir / "shots.csv", std::string(kManifestHeader) + shot_row("s1", "s1", "0") +
                                    shot_row("s2", "s2", "0") + shot_row("s3", "s3", "0"));
  const pid_t batch = start_process({facegraph_binary(), "batch", base_preset().string(),
                                     "--manifest", (dir / "shots.csv").string(), "--jobs", "1"},
                                    dir / "batch.out");
  ASSERT_GT(batch, 0);
  // The first shot has started once its log exists.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir / "s1/facegraph.log") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(dir / "s1/facegraph.log"));
  kill(batch, SIGTERM);
  EXPECT_EQ(wait_exit_code(batch), 130);
  const std::string out = read_text(dir / "batch.out");
  EXPECT_NE(out.find("stopping 1 running shot"), std::string::npos) << out;
  EXPECT_NE(summary_row(out, "s3").find("cancelled"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "s3"));
  EXPECT_TRUE(processes_mentioning((dir / "shots.csv").string()).empty());
}

}  // namespace
}  // namespace fg::testing
