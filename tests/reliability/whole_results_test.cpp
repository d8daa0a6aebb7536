// Whole results (core/io/output_set.hpp): the output folder of `facegraph run` always holds one
// run's complete set of outputs. The base preset plus an OBJ-shapes export is run on the 6-frame
// sample with two target rigs, 14 shapes and 8 shapes, so that every output says which rig it
// came from: rig.glb's morph targets, weights.csv's columns, rig/shapes/*.obj and report.json's
// run id must agree with each other and with facegraph-run.json, the manifest naming every file.
// Checked after SIGTERM mid-export, after two runs into one folder at once and after a re-run
// with fewer shapes; also the temporary sweep (only this host's dead processes) and `facegraph
// sample` refusing a folder it did not write.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "core/io/atomic_file.hpp"
#include "core/io/gltf.hpp"
#include "core/io/output_set.hpp"
#include "core/io/weights.hpp"
#include "tests/reliability/program.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr int kKeptShapes = 8;

// <root>/out/sample (6 frames), <root>/samples/base.json (the base preset with an OBJ-shapes
// export of the rig), <root>/fewer/target (the sample's target rig with its first 8 shapes).
struct Workspace {
  fs::path root;
  fs::path graph() const { return root / "samples" / "base.json"; }
  fs::path fewer_rig() const { return root / "fewer" / "target"; }
  std::vector<std::string> run(const fs::path& out, bool fewer = false) const {
    std::vector<std::string> args = {
        "run",          graph().string(),       "--out", out.string(), "--quiet",
        "--allow-path", (root / "out").string()};
    if (fewer) args.insert(args.end(), {"--set", "target_rig=" + fewer_rig().string()});
    return args;
  }
};

const Workspace& workspace() {
  static const Workspace w = [] {
    Workspace ws{fs::temp_directory_path() /
                 ("facegraph-whole-results-" + std::to_string(::getpid()))};
    fs::remove_all(ws.root);
    fs::create_directories(ws.root / "samples");
    json preset =
        json::parse(read_file(fs::path(FACEGRAPH_SOURCE_DIR) / "samples" / "base_retarget.json"));
    preset["nodes"].push_back({{"name", "ExportShapes"},
                               {"type", "Export"},
                               {"type_version", 1},
                               {"params", {{"format", "obj_shapes"}, {"path", "rig"}}}});
    preset["wires"].push_back({{"from", "TargetRig.rig"}, {"to", "ExportShapes.rig"}});
    write_file_atomically(ws.graph(), preset.dump(2));
    const fs::path sample = ws.root / "out" / "sample";
    const testing::ProgramResult made =
        testing::run_program({"sample", "--out", sample.string(), "--frames", "6"}, ws.root);
    if (made.exit_code != 0) throw std::runtime_error("facegraph sample failed: " + made.err);
    fs::create_directories(ws.fewer_rig() / "shapes");
    fs::copy_file(sample / "target" / "neutral.obj", ws.fewer_rig() / "neutral.obj");
    std::vector<fs::path> shapes;
    for (const auto& e : fs::directory_iterator(sample / "target" / "shapes"))
      shapes.push_back(e.path());
    std::sort(shapes.begin(), shapes.end());
    for (int i = 0; i < kKeptShapes; ++i)
      fs::copy_file(shapes[i], ws.fewer_rig() / "shapes" / shapes[i].filename());
    return ws;
  }();
  return w;
}

class WorkspaceCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(workspace().root, ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new WorkspaceCleanup);

std::set<std::string> obj_stems(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.insert(e.path().stem().string());
  return names;
}

// Asserts that `out` holds exactly one run's outputs; returns that run's shape count.
size_t expect_one_whole_set(const fs::path& out) {
  const std::optional<OutputManifest> manifest = read_output_manifest(out);
  if (!manifest) {
    ADD_FAILURE() << out << " has no manifest";
    return 0;
  }
  EXPECT_EQ(manifest->state, "complete");
  const std::set<std::string> entries(manifest->entries.begin(), manifest->entries.end());
  EXPECT_EQ(entries, (std::set<std::string>{"report.json", "rig", "rig.glb", "weights.csv"}));
  std::set<std::string> listed;
  for (const OutputManifestFile& f : manifest->files) {
    listed.insert(f.path);
    EXPECT_EQ(fs::file_size(out / f.path), f.bytes) << f.path;
  }
  std::set<std::string> present = {"report.json", "rig.glb", "weights.csv"};
  for (const auto& e : fs::recursive_directory_iterator(out / "rig"))
    if (e.is_regular_file()) present.insert(e.path().lexically_relative(out).generic_string());
  EXPECT_EQ(listed, present) << "the manifest lists other files than the run's";

  EXPECT_EQ(json::parse(read_file(out / "report.json")).at("run"), manifest->run);
  const std::vector<std::string> glb = read_gltf_rig(out / "rig.glb").shape_names;
  const std::vector<std::string> csv = read_weights_csv(out / "weights.csv").shape_names;
  const std::set<std::string> objs = obj_stems(out / "rig" / "shapes");
  EXPECT_EQ(std::set<std::string>(glb.begin(), glb.end()), objs) << "rig.glb and rig/shapes";
  EXPECT_EQ(std::set<std::string>(csv.begin(), csv.end()), objs) << "weights.csv and rig/shapes";
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name != "rig.glb.tmp" && name.find(".tmp-") == std::string::npos)
        << name << " was left in place";
  }
  return objs.size();
}

bool staging_has_a_file(const fs::path& out) {
  std::error_code ec;
  for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind(".facegraph-stage-", 0) != 0) continue;
    for (fs::recursive_directory_iterator f(it->path(), ec), stop; !ec && f != stop;
         f.increment(ec))
      if (f->is_regular_file()) return true;
  }
  return false;
}

TEST(WholeResults, SigtermMidExportLeavesOneRunsWholeSet) {
  testing::TempFolder tmp;
  const fs::path out = tmp / "out";
  const Workspace& ws = workspace();
  ASSERT_EQ(testing::run_program(ws.run(out), tmp.path()).exit_code, 0);
  ASSERT_EQ(expect_one_whole_set(out), 14u);

  std::mt19937 random(2011);
  int mid_export = 0;
  for (int i = 0; i < 8; ++i) {
    SCOPED_TRACE("stop " + std::to_string(i));
    // Alternate the rig so a mixed set would show: 8 shapes against 14.
    const pid_t pid = testing::start_program(ws.run(out, i % 2 == 0));
    const Clock::time_point deadline = Clock::now() + std::chrono::seconds(60);
    while (!staging_has_a_file(out) && Clock::now() < deadline &&
           ::waitpid(pid, nullptr, WNOHANG) == 0)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    if (staging_has_a_file(out)) ++mid_export;
    std::this_thread::sleep_for(
        std::chrono::microseconds(std::uniform_int_distribution<int>(0, 30000)(random)));
    ::kill(pid, SIGTERM);
    testing::wait_program(pid);
    const size_t shapes = expect_one_whole_set(out);
    EXPECT_TRUE(shapes == 14u || shapes == size_t{kKeptShapes}) << shapes;
  }
  EXPECT_GE(mid_export, 4) << "the stops must hit the export, or the test proves nothing";

  // The next complete run removes the stopped runs' staging folders (this host, dead pids).
  ASSERT_EQ(testing::run_program(ws.run(out, true), tmp.path()).exit_code, 0);
  EXPECT_EQ(expect_one_whole_set(out), size_t{kKeptShapes});
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string().rfind(".facegraph-stage-", 0), 0u) << e.path();
}

TEST(WholeResults, TwoConcurrentRunsLeaveOneRunsWholeSet) {
  testing::TempFolder tmp;
  const fs::path out = tmp / "out";
  const Workspace& ws = workspace();
  std::set<size_t> winners;
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const pid_t a = testing::start_program(ws.run(out, false));
    const pid_t b = testing::start_program(ws.run(out, true));
    EXPECT_EQ(testing::wait_program(a), 0);
    EXPECT_EQ(testing::wait_program(b), 0);
    winners.insert(expect_one_whole_set(out));
  }
  for (size_t w : winners) EXPECT_TRUE(w == 14u || w == size_t{kKeptShapes}) << w;
}

TEST(WholeResults, RerunWithFewerShapesLeavesNoStaleFile) {
  testing::TempFolder tmp;
  const fs::path out = tmp / "out";
  const Workspace& ws = workspace();
  ASSERT_EQ(testing::run_program(ws.run(out), tmp.path()).exit_code, 0);
  ASSERT_EQ(expect_one_whole_set(out), 14u);
  testing::write_text(out / "notes.txt", "the user's own file");
  const std::string first_run = read_output_manifest(out)->run;

  ASSERT_EQ(testing::run_program(ws.run(out, true), tmp.path()).exit_code, 0);
  EXPECT_EQ(expect_one_whole_set(out), size_t{kKeptShapes});
  EXPECT_NE(read_output_manifest(out)->run, first_run);
  EXPECT_EQ(read_file(out / "notes.txt"), "the user's own file") << "not the run's file";

  // An output the new run no longer writes goes with the run that wrote it.
  json preset = json::parse(read_file(ws.graph()));
  for (json& node : preset["nodes"])
    if (node["name"] == "ExportWeights") node["params"]["path"] = "weights_v2.csv";
  // Beside the preset, whose relative input paths it keeps.
  const fs::path graph2 = ws.graph().parent_path() / "renamed_weights.json";
  write_file_atomically(graph2, preset.dump(2));
  ASSERT_EQ(testing::run_program({"run", graph2.string(), "--out", out.string(), "--quiet",
                                  "--allow-path", (ws.root / "out").string()},
                                 tmp.path())
                .exit_code,
            0);
  fs::remove(graph2);
  EXPECT_FALSE(fs::exists(out / "weights.csv")) << "the earlier run's weights.csv stayed";
  EXPECT_TRUE(fs::exists(out / "weights_v2.csv"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
}

TEST(WholeResults, RefusesToReplaceAFolderNoRunWrote) {
  testing::TempFolder tmp;
  const fs::path out = tmp / "out";
  testing::write_text(out / "rig" / "mine.txt", "hand-made");
  const testing::ProgramResult r = testing::run_program(workspace().run(out), tmp.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((out / "rig").string() +
                       ": this run would replace the folder, but no earlier facegraph run wrote "
                       "it"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_file(out / "rig" / "mine.txt"), "hand-made");
  EXPECT_FALSE(fs::exists(out / "rig.glb")) << "nothing of a refused set may land";
  EXPECT_FALSE(fs::exists(out / kRunManifestName));
}

TEST(WholeResults, TheSweepRemovesOnlyThisHostsDeadTemporaries) {
  testing::TempFolder tmp;
  const fs::path out = tmp / "out";
  const pid_t dead = testing::start_program({"--version"});
  testing::wait_program(dead);
  const std::string local_dead = host_tag() + "-" + std::to_string(dead) + "-0";
  const std::string other_host = "render-node-17-" + std::to_string(dead) + "-0";
  const std::string other_host_tag = "rendernode17-" + std::to_string(dead) + "-0";
  testing::write_text(out / ("rig.glb.tmp-" + local_dead), "killed here");
  testing::write_text(out / ("rig.glb.tmp-" + other_host_tag), "in progress elsewhere");
  testing::write_text(out / ("weights.csv.tmp-" + other_host), "not a tag");
  testing::write_text(out / (".facegraph-stage-" + local_dead) / "rig.glb", "killed here");
  testing::write_text(out / (".facegraph-stage-" + other_host_tag) / "rig.glb", "elsewhere");
  ASSERT_EQ(testing::run_program(workspace().run(out), tmp.path()).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / ("rig.glb.tmp-" + local_dead)));
  EXPECT_FALSE(fs::exists(out / (".facegraph-stage-" + local_dead)));
  EXPECT_TRUE(fs::exists(out / ("rig.glb.tmp-" + other_host_tag)));
  EXPECT_TRUE(fs::exists(out / ("weights.csv.tmp-" + other_host)));
  EXPECT_TRUE(fs::exists(out / (".facegraph-stage-" + other_host_tag) / "rig.glb"));
}

// A run SIGKILLed while moving its files in (manifest "committing"; two entries moved, two still
// staged) is finished by the next OutputSet in that folder, so the folder holds its whole set.
TEST(WholeResults, ACommitKilledHalfwayIsFinishedByTheNextRun) {
  testing::TempFolder tmp;
  const fs::path out = tmp / "out", killed = tmp / "killed";
  ASSERT_EQ(testing::run_program(workspace().run(out), tmp.path()).exit_code, 0);
  ASSERT_EQ(testing::run_program(workspace().run(killed, true), tmp.path()).exit_code, 0);
  const OutputManifest before = *read_output_manifest(out);

  const pid_t dead = testing::start_program({"--version"});
  testing::wait_program(dead);
  OutputManifest interrupted = *read_output_manifest(killed);
  interrupted.state = "committing";
  interrupted.pid = dead;
  interrupted.replacing = before.entries;
  interrupted.staging = ".facegraph-stage-" + host_tag() + "-" + std::to_string(dead) + "-0";
  interrupted.files.clear();
  const fs::path staging = out / interrupted.staging;
  fs::create_directories(staging);
  for (const char* moved : {"report.json", "weights.csv"}) fs::rename(killed / moved, out / moved);
  for (const char* staged : {"rig", "rig.glb"}) fs::rename(killed / staged, staging / staged);
  json manifest = json::parse(read_file(killed / kRunManifestName));
  manifest["state"] = interrupted.state;
  manifest["pid"] = interrupted.pid;
  manifest["replacing"] = interrupted.replacing;
  manifest["staging"] = interrupted.staging;
  manifest["files"] = json::array();
  write_file_atomically(out / kRunManifestName, manifest.dump(2));
  ASSERT_EQ(read_output_manifest(out)->state, "committing");

  { const OutputSet next(out); }
  EXPECT_EQ(expect_one_whole_set(out), static_cast<size_t>(kKeptShapes));
  EXPECT_EQ(read_output_manifest(out)->run, interrupted.run);
  EXPECT_FALSE(fs::exists(staging)) << "the finished run's staging folder is swept";
}

TEST(WholeResults, SampleRefusesAFolderItDidNotWrite) {
  testing::TempFolder tmp;
  const fs::path out = tmp / "case";
  const std::vector<std::string> sample = {"sample", "--out", out.string(), "--frames", "3"};
  testing::write_text(out / "notes.txt", "mine");
  testing::ProgramResult r = testing::run_program(sample, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(out.string() + ": the folder holds " + (out / "notes.txt").string() +
                       ", which an earlier run did not write"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_file(out / "notes.txt"), "mine");
  fs::remove(out / "notes.txt");

  ASSERT_EQ(testing::run_program(sample, tmp.path()).exit_code, 0);
  ASSERT_EQ(testing::run_program(sample, tmp.path()).exit_code, 0) << "its own case is replaced";
  EXPECT_EQ(read_output_manifest(out)->state, "complete");

  // A case the user has edited (a shape sculpted further) is the user's now.
  const fs::path edited = out / "target" / "shapes" / "jawOpen.obj";
  ASSERT_TRUE(fs::exists(edited));
  testing::write_text(edited, read_file(edited) + "# sculpted\n");
  r = testing::run_program(sample, tmp.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(edited.string() + ", which was changed since"), std::string::npos) << r.err;
  EXPECT_NE(read_file(edited).find("# sculpted"), std::string::npos);
}

}  // namespace
}  // namespace fg
