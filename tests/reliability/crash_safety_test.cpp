// Crash safety: `facegraph run` of an export-heavy graph (the sample's target rig as OBJ shapes
// and a .glb, 12 ground-truth frames as OBJs: 28 files, 13 MB) is killed with SIGKILL many
// times, half of them right after the first temporary file of the atomic writer appears (so
// mid-export), half after a random delay within an uninterrupted run's duration. After every
// kill each file under a final name in OUT is byte-identical to the previous good output (the
// inputs do not change, so a complete new file is identical too), none is missing, the manifest
// facegraph-run.json (whose run id changes) is complete, or "committing" if the kill hit the moves
// (the next OutputSet there finishes that commit), and the only other files are the killed run's
// staging folder and temporaries. The next complete run removes those (this host's dead
// processes' temporaries, core/io/atomic_file.cpp and core/io/output_set.cpp).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <random>
#include <thread>

#include "core/io/output_set.hpp"
#include "tests/reliability/program.hpp"
#include "tests/reliability/repeat_count.hpp"
#include "tests/support/sample_graph.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using testing::is_temporary_name;
using testing::snapshot;

const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new testing::SampleCaseCleanup);
// 30 kills; FACEGRAPH_CRASH_KILLS lowers it for the sanitizer stage.
const int kKills = testing::repeat_count("FACEGRAPH_CRASH_KILLS", 30);

std::string export_graph() {
  const fs::path sample = testing::sample_root() / "out" / "sample";
  return R"({ "format_version": 1,
  "nodes": [
    { "name": "Rig", "type": "Load Rig", "type_version": 1,
      "params": { "path": ")" +
         (sample / "target").string() + R"(" } },
    { "name": "Frames", "type": "Load Animation", "type_version": 1,
      "params": { "path": ")" +
         (sample / "truth").string() + R"(", "frames": "1-12" } },
    { "name": "ExportShapes", "type": "Export", "type_version": 1,
      "params": { "format": "obj_shapes", "path": "shapes" } },
    { "name": "ExportFrames", "type": "Export", "type_version": 1,
      "params": { "format": "obj_frames", "path": "frames" } },
    { "name": "ExportRig", "type": "Export", "type_version": 1,
      "params": { "format": "gltf", "path": "rig.glb" } } ],
  "wires": [
    { "from": "Rig.rig", "to": "ExportShapes.rig" },
    { "from": "Rig.rig", "to": "ExportFrames.rig" },
    { "from": "Frames.animation", "to": "ExportFrames.animation" },
    { "from": "Rig.rig", "to": "ExportRig.rig" } ] })";
}

bool any_temporary_file(const fs::path& folder) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file() && is_temporary_name(it->path().filename().string())) return true;
  return false;
}

TEST(CrashSafety, SigkillDuringExportLeavesThePreviousOutputsIntact) {
  testing::TempFolder tmp;
  const fs::path graph_file = tmp / "export.json";
  write_file_atomically(graph_file, export_graph());
  const fs::path out = tmp / "out";
  // The graph reads the shared sample by absolute paths, outside its own folder: allowed.
  const std::vector<std::string> args = {"run",
                                         graph_file.string(),
                                         "--out",
                                         out.string(),
                                         "--quiet",
                                         "--allow-path",
                                         (testing::sample_root() / "out" / "sample").string()};

  const Clock::time_point start = Clock::now();
  ASSERT_EQ(testing::run_program(args, tmp.path()).exit_code, 0);
  const double run_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const std::map<std::string, std::string> good = snapshot(out);
  ASSERT_GE(good.size(), 25u);

  std::mt19937 random(2011);
  int mid_export_kills = 0, mid_commit_kills = 0;
  for (int i = 0; i < kKills; ++i) {
    SCOPED_TRACE("kill " + std::to_string(i));
    const pid_t pid = testing::start_program(args);
    if (i % 2 == 0) {
      // Wait for the first temporary file (the export has begun), then a few milliseconds more.
      const Clock::time_point deadline = Clock::now() + std::chrono::seconds(30);
      // WNOWAIT: a run that ends first stays a zombie, so the kill below still aims at our child.
      auto running = [pid] {
        siginfo_t info{};
        return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
               info.si_pid == 0;
      };
      while (!any_temporary_file(out) && Clock::now() < deadline && running())
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      std::this_thread::sleep_for(
          std::chrono::microseconds(std::uniform_int_distribution<int>(0, 20000)(random)));
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(
          std::uniform_real_distribution<double>(0.0, run_seconds)(random)));
    }
    ::kill(pid, SIGKILL);
    testing::wait_program(pid);

    // A kill while the files move in leaves "committing"; the next run in the folder finishes
    // that commit first (core/io/output_set.hpp). Every file under a final name is already whole.
    const std::string state = read_output_manifest(out)->state;
    ASSERT_TRUE(state == "complete" || state == "committing") << state;
    const std::map<std::string, std::string> now = snapshot(out);
    bool temporaries = false;
    for (const auto& [name, bytes] : now) {
      if (is_temporary_name(name)) {
        temporaries = true;
        continue;
      }
      if (name == kRunManifestName) continue;
      const auto it = good.find(name);
      ASSERT_NE(it, good.end()) << name << " appeared under a final name";
      ASSERT_TRUE(it->second == bytes) << name << " was damaged";
    }
    for (const auto& [name, bytes] : good) ASSERT_TRUE(now.count(name)) << name << " was lost";
    if (temporaries) ++mid_export_kills;
    if (state == "committing") {
      ++mid_commit_kills;
      { const OutputSet next(out); }
      ASSERT_EQ(read_output_manifest(out)->state, "complete") << "the next run finishes it";
    }
  }
  // The kills must really have hit the export, or the test proves nothing.
  EXPECT_GE(mid_export_kills, kKills / 4);
  RecordProperty("mid_export_kills", mid_export_kills);
  RecordProperty("mid_commit_kills", mid_commit_kills);

  // A complete run afterwards gives the same outputs and removes the killed runs' temporaries.
  ASSERT_EQ(testing::run_program(args, tmp.path()).exit_code, 0);
  const std::map<std::string, std::string> after = snapshot(out);
  for (const auto& [name, bytes] : after) {
    EXPECT_FALSE(is_temporary_name(name)) << name << " was not cleaned up";
    EXPECT_TRUE(good.count(name) && (name == kRunManifestName || good.at(name) == bytes)) << name;
  }
  EXPECT_EQ(after.size(), good.size());
}

}  // namespace
}  // namespace fg
