// `facegraph batch --engine slurm` on a real single-node Slurm cluster started for the test
// (tests/cli/slurm_cluster.hpp): a 4-shot array job with --wait, every shot's outputs, --status,
// a re-submission that skips every shot, a partition the cluster lacks; then the daemons stop
// and nothing of ours may be left running.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <thread>

#include "tests/cli/batch_case.hpp"
#include "tests/cli/slurm_cluster.hpp"

namespace fg::testing {
namespace {

namespace fs = std::filesystem;

TEST(BatchSlurm, FourShotArrayJobOnALocalCluster) {
  if (const std::string missing = SlurmCluster::missing_requirements(); !missing.empty())
    GTEST_SKIP() << missing;
  TempFolder dir;
  make_sample(dir.path());
  write_text(dir / "shots.csv", std::string(kManifestHeader) +
                                    shot_row("sh010", "shots/sh010", "0") +
                                    shot_row("sh020", "shots/sh020", "0.001") +
                                    shot_row("sh030", "shots/sh030", "0.01") +
                                    shot_row("sh040", "shots/sh040", "0.1"));
  const fs::path batch_dir = dir / "farm";
  {
    SlurmCluster cluster(dir / "cluster");
    const std::vector<std::string> slurm_args = {"--engine",       "slurm",
                                                 "--batch-dir",    batch_dir.string(),
                                                 "--max-parallel", "2",
                                                 "--time",         "10",
                                                 "--mem",          "1G",
                                                 "--threads",      "1",
                                                 "--sbatch-arg",   "--comment=facegraph-test",
                                                 "--wait"};
    const ProcessResult r = run_batch(dir / "shots.csv", slurm_args, cluster.env());
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err << cluster.logs();
    std::smatch match;
    ASSERT_TRUE(std::regex_search(r.out, match, std::regex("submitted Slurm job ([0-9]+)")))
        << r.out;
    const std::string job = match[1];
    EXPECT_NE(r.out.find("4 shots: 4 done"), std::string::npos) << r.out;
    for (const char* shot : {"sh010", "sh020", "sh030", "sh040"}) {
      expect_shot_done(dir / "shots" / shot, job);
      EXPECT_EQ(read_json(dir / "shots" / shot / "batch.json")["shot"], shot);
    }
    EXPECT_NE(read_text(dir / "shots/sh010/weights.csv"),
              read_text(dir / "shots/sh040/weights.csv"));
    const std::string script = read_text(batch_dir / "batch.sbatch");
    for (const std::string& line :
         {std::string("#SBATCH --array=0-3%2\n"), std::string("#SBATCH --time=10\n"),
          std::string("#SBATCH --mem=1G\n"), std::string("#SBATCH --cpus-per-task=1\n"),
          std::string("#SBATCH --comment=facegraph-test\n"),
          "exec '" + facegraph_binary() + "' batch"})
      EXPECT_NE(script.find(line), std::string::npos) << script << "\nmissing: " << line;
    for (int task = 0; task < 4; ++task)
      EXPECT_TRUE(fs::exists(batch_dir / "logs" / ("task-" + std::to_string(task) + ".out")));

    const ProcessResult status =
        run_process({facegraph_binary(), "batch", "--status", batch_dir.string()}, cluster.env());
    EXPECT_EQ(status.exit_code, 0) << status.out << status.err;
    EXPECT_NE(status.out.find("slurm job " + job), std::string::npos) << status.out;
    EXPECT_NE(status.out.find("4 shots: 4 done"), std::string::npos) << status.out;

    // Submitted again, every task finds its shot up to date.
    const ProcessResult again = run_batch(dir / "shots.csv", slurm_args, cluster.env());
    EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
    EXPECT_NE(again.out.find("4 shots: 4 skipped"), std::string::npos) << again.out;

    // A task cancelled before it ran leaves no record of this job: --status says it failed.
    const ProcessResult forced = run_batch(
        dir / "shots.csv",
        {"--engine", "slurm", "--batch-dir", batch_dir.string(), "--max-parallel", "2", "--force"},
        cluster.env());
    ASSERT_EQ(forced.exit_code, 0) << forced.err;
    ASSERT_TRUE(std::regex_search(forced.out, match, std::regex("submitted Slurm job ([0-9]+)")));
    const std::string forced_job = match[1];
    EXPECT_EQ(run_process({"scancel", forced_job + "_3"}, cluster.env()).exit_code, 0);
    ProcessResult later;
    for (int poll = 0; poll < 600; ++poll) {
      later =
          run_process({facegraph_binary(), "batch", "--status", batch_dir.string()}, cluster.env());
      if (later.exit_code != 3) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    EXPECT_EQ(later.exit_code, 1) << later.out << later.err;
    EXPECT_NE(later.out.find("4 shots: 3 done, 1 failed"), std::string::npos) << later.out;
    EXPECT_NE(later.out.find("no result from task " + forced_job + "_3"), std::string::npos)
        << later.out;

    const ProcessResult bad =
        run_batch(dir / "shots.csv", {"--engine", "slurm", "--partition", "nosuch"}, cluster.env());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("--partition nosuch: the cluster has no such partition"),
              std::string::npos)
        << bad.err;

    const ProcessResult queue = run_process({"squeue", "-h"}, cluster.env());
    EXPECT_EQ(queue.out, "") << "jobs left in the queue";
    EXPECT_TRUE(cluster.stop()) << "a daemon needed SIGKILL\n" << cluster.logs();
    const std::vector<std::string> left = cluster.leftovers();
    EXPECT_TRUE(left.empty()) << "still running: " << ::testing::PrintToString(left);
  }
  EXPECT_TRUE(processes_mentioning(dir.path().string()).empty());
}

TEST(BatchSlurm, MissingSbatchIsAClearError) {
  TempFolder dir;
  make_sample(dir.path());
  fs::create_directories(dir / "bin");
  write_text(dir / "shots.csv", std::string(kManifestHeader) + shot_row("sh010", "sh010", "0"));
  const ProcessResult r =
      run_batch(dir / "shots.csv", {"--engine", "slurm"}, {{"PATH", (dir / "bin").string()}});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sbatch not found on PATH"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "sh010"));
}

}  // namespace
}  // namespace fg::testing
