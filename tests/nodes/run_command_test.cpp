// `facegraph run / validate / nodes`: runs the real program on the sample presets and checks exit
// codes, messages and what it writes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/io/gltf.hpp"
#include "core/io/obj.hpp"
#include "core/io/retarget_case.hpp"
#include "core/io/rig.hpp"
#include "core/io/vertex_mask.hpp"
#include "core/io/weights.hpp"
#include "core/subdivision.hpp"
#include "tests/support/marker_capture.hpp"
#include "tests/support/sample_graph.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using testing::sample_root;

const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new testing::SampleCaseCleanup);
const fs::path kProgram = fs::path(FACEGRAPH_BINARY_DIR) / "cli" / "facegraph";
const fs::path kSamples = fs::path(FACEGRAPH_SOURCE_DIR) / "samples";

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

Outcome run_shell(const std::string& command) {
  Outcome o;
  FILE* p = ::popen(("{ " + command + "; } 2>&1").c_str(), "r");
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) o.output.append(buf, n);
  const int status = ::pclose(p);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

Outcome run(const std::string& args) {
  return run_shell(kProgram.string() + " " + args);
}

// The same, run from the folder `dir` (relative paths in args are its).
Outcome run_in(const fs::path& dir, const std::string& args) {
  return run_shell("cd '" + dir.string() + "' && " + kProgram.string() + " " + args);
}

std::string case_sets() {
  const fs::path c = sample_root() / "out" / "sample";
  return " --set source_neutral=" + (c / "source" / "neutral.obj").string() +
         " --set source_animation=" + (c / "source" / "frames").string() +
         " --set target_rig=" + (c / "target").string() +
         " --set markers=" + (c / "markers.json").string() +
         " --set regions=" + (c / "regions.json").string() +
         " --set truth=" + (c / "truth").string();
}

class RunCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kProgram)) GTEST_SKIP() << kProgram << " is not built (ninja facegraph)";
    out_ = sample_root() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(out_);
  }
  std::string preset(const char* name) const { return "run " + (kSamples / name).string(); }
  fs::path out_;
};

TEST_F(RunCommand, SupplementalPresetPrintsTheReportAndWrites) {
  const Outcome o = run(preset("supplemental_retarget.json") + case_sets() + " --out " +
                        out_.string() + " --frames 1-20");
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("base"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("supplemental"), std::string::npos) << o.output;
  for (const char* f :
       {"rig.glb", "rig.fbx", "weights.csv", "weights_base.csv", "report.json", "rig/neutral.obj"})
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
  const auto report = nlohmann::json::parse(read_file(out_ / "report.json"));
  EXPECT_EQ(report["summary"]["frames"], 20);  // --frames limits what the analysis sees
}

TEST_F(RunCommand, ResultsDoNotDependOnThreads) {
  ASSERT_EQ(run(preset("supplemental_retarget.json") + case_sets() + " --quiet --threads 1 --out " +
                (out_ / "t1").string())
                .code,
            0);
  // The second run also logs JSON lines: each node's recorded cook, the same figures as in
  // report.json's timings_ms and output_bytes.
  const Outcome logged = run(preset("supplemental_retarget.json") + case_sets() +
                             " --log json --threads 2 --out " + (out_ / "t2").string());
  ASSERT_EQ(logged.code, 0) << logged.output;
  EXPECT_EQ(read_file(out_ / "t1" / "weights.csv"), read_file(out_ / "t2" / "weights.csv"));

  const auto report = nlohmann::json::parse(read_file(out_ / "t2" / "report.json"));
  ASSERT_TRUE(report["timings_ms"].is_object());
  EXPECT_TRUE(report["timings_ms"].contains("Report")) << report["timings_ms"].dump();
  EXPECT_GT(report["output_bytes"]["Report"].get<double>(), 0);
  std::istringstream lines(logged.output);
  int matched = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line);
    if (j.value("event", "") != "node" || j["state"] != "clean") continue;
    EXPECT_GE(j["cook_ms"].get<double>(), 0.0) << line;
    const std::string node = j["node"];
    if (!report["timings_ms"].contains(node)) continue;  // not upstream of the report's Export
    EXPECT_EQ(j["cook_ms"], report["timings_ms"][node]) << node;
    EXPECT_EQ(j["output_bytes"], report["output_bytes"][node]) << node;
    ++matched;
  }
  EXPECT_EQ(matched, static_cast<int>(report["timings_ms"].size())) << logged.output;
}

TEST_F(RunCommand, MissingSampleNamesTheParameterAndTheCommand) {
  fs::create_directories(out_ / "samples");
  fs::copy_file(kSamples / "base_retarget.json", out_ / "samples" / "base_retarget.json");
  const Outcome o = run("run " + (out_ / "samples" / "base_retarget.json").string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("source_neutral"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("facegraph sample --out"), std::string::npos) << o.output;
}

TEST_F(RunCommand, BadCommandLineIsExitCode2) {
  Outcome o = run(preset("base_retarget.json") + case_sets() + " --set no_such=1");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("exposes"), std::string::npos) << o.output;
  o = run(preset("supplemental_retarget.json") + case_sets() + " --set variance_kept=2");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("variance_kept"), std::string::npos) << o.output;
  o = run(preset("base_retarget.json") + case_sets() + " --frames 9-x");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("--frames"), std::string::npos) << o.output;
  EXPECT_EQ(run("run --no-such-option x").code, 2);
}

TEST_F(RunCommand, EvaluationFailureIsExitCode1NamingTheNode) {
  fs::create_directories(out_ / "empty_rig");
  const Outcome o = run(preset("base_retarget.json") + case_sets() + " --set target_rig=" +
                        (out_ / "empty_rig").string() + " --out " + out_.string());
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("TargetRig"), std::string::npos) << o.output;
}

TEST_F(RunCommand, MalformedGraphIsExitCode2) {
  fs::create_directories(out_);
  write_file_atomically(out_ / "bad.json", std::string("{ \"format_version\": 1, \"nodes\": [ }"));
  EXPECT_EQ(run("run " + (out_ / "bad.json").string()).code, 2);
  const Outcome o = run("validate " + (out_ / "bad.json").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("bad.json"), std::string::npos) << o.output;
  // The sample presets read ../out/sample, outside their folder: valid where that is allowed,
  // and validate lists every file they would read and write.
  const std::string allow = " --allow-path " + (kSamples.parent_path() / "out" / "sample").string();
  EXPECT_EQ(run("validate " + (kSamples / "supplemental_retarget.json").string() + allow).code, 0);
  const Outcome base = run("validate " + (kSamples / "base_retarget.json").string() + allow +
                           " --out " + out_.string());
  EXPECT_EQ(base.code, 0) << base.output;
  EXPECT_NE(base.output.find(
                "reads:\n  " +
                (kSamples.parent_path() / "out" / "sample" / "source" / "neutral.obj").string() +
                "  (node 'SourceNeutral' parameter 'path', allowed by --allow-path "),
            std::string::npos)
      << base.output;
  EXPECT_NE(base.output.find("writes:\n  " + (out_ / "rig.glb").string() +
                             "  (node 'ExportRig' parameter 'path')"),
            std::string::npos)
      << base.output;
  const Outcome refused = run("validate " + (kSamples / "base_retarget.json").string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("reads outside the preset's folder"), std::string::npos)
      << refused.output;
}

TEST_F(RunCommand, NodesCatalogueAndDocsAreInSync) {
  const Outcome json = run("nodes --json");
  ASSERT_EQ(json.code, 0);
  const auto j = nlohmann::json::parse(json.output);
  std::vector<std::string> names;
  for (const auto& t : j["node_types"]) names.push_back(t["name"]);
  for (const char* type :
       {nodes::kLoadMesh, nodes::kLoadRig, nodes::kLoadAnimation, nodes::kOpenSequence,
        nodes::kLoadMarkers, nodes::kTpsMatch, nodes::kPcaCompare, nodes::kNnlsSolve,
        nodes::kShellSculpt, nodes::kApplyWeights, nodes::kErrorReport, nodes::kSubdivide,
        nodes::kExport})
    EXPECT_NE(std::find(names.begin(), names.end(), type), names.end()) << type;
  const Outcome md = run("nodes --markdown");
  ASSERT_EQ(md.code, 0);
  EXPECT_EQ(md.output, read_file(fs::path(FACEGRAPH_SOURCE_DIR) / "docs" / "nodes.md"))
      << "docs/nodes.md is stale: facegraph nodes --markdown > docs/nodes.md";
}

// `facegraph retarget CASE` is the supplemental preset on the case's files: the same bytes (the
// reports but for their run ids).
TEST_F(RunCommand, RetargetIsTheSupplementalPreset) {
  const fs::path c = sample_root() / "out" / "sample";
  const Outcome shortcut = run("retarget " + c.string() + " --frames 1-20 --quiet --out " +
                               (out_ / "retarget").string());
  ASSERT_EQ(shortcut.code, 0) << shortcut.output;
  EXPECT_EQ(shortcut.output, "");
  ASSERT_EQ(run(preset("supplemental_retarget.json") + case_sets() +
                " --frames 1-20 --quiet --out " + (out_ / "run").string())
                .code,
            0);
  for (const char* f : {"rig.glb", "rig.fbx", "weights.csv", "weights_base.csv", "rig/neutral.obj"})
    EXPECT_EQ(read_file(out_ / "retarget" / f), read_file(out_ / "run" / f)) << f;
  // The reports differ only in the id of the run that wrote them and in the wall times of the
  // same nodes.
  auto shortcut_report = nlohmann::json::parse(read_file(out_ / "retarget" / "report.json"));
  auto run_report = nlohmann::json::parse(read_file(out_ / "run" / "report.json"));
  EXPECT_NE(shortcut_report["run"], run_report["run"]);
  ASSERT_EQ(shortcut_report["timings_ms"].size(), run_report["timings_ms"].size());
  for (const auto& [node, ms] : run_report["timings_ms"].items())
    EXPECT_TRUE(shortcut_report["timings_ms"].contains(node)) << node;
  for (const char* varying : {"run", "timings_ms"}) {
    shortcut_report.erase(varying);
    run_report.erase(varying);
  }
  EXPECT_EQ(shortcut_report, run_report);
}

// A marker capture (no source/neutral.obj) runs the mocap preset: with stable markers, a rigid and
// an expression-aware retarget, keeping the one whose held-out markers fit better, as the report
// and the summary say; told not to choose, or to stabilise with the expression outright, one.
TEST_F(RunCommand, RetargetOfAMarkerCaptureKeepsTheBetterHeadStabilisation) {
  const fs::path c = out_ / "capture";
  write_case(c, testing::marker_capture(read_case(sample_root() / "out" / "sample")));
  const std::string stable =
      " --stable-markers nose_bridge,eye_corner_inner_L,eye_corner_inner_R,temple_L,temple_R";
  auto retarget = [&](const std::string& name, const std::string& options) {
    const Outcome o = run("retarget " + c.string() + stable + options + " --frames 1-20 --out " +
                          (out_ / name).string());
    EXPECT_EQ(o.code, 0) << o.output;
    return std::make_pair(o.output, nlohmann::json::parse(read_file(out_ / name / "report.json")));
  };
  const auto [printed, report] = retarget("chosen", "");
  ASSERT_TRUE(report.contains("choice")) << report.dump(2);
  const auto& candidates = report["choice"]["candidates"];
  ASSERT_EQ(candidates.size(), 2u);
  EXPECT_EQ(candidates[0]["name"], "rigid");
  EXPECT_EQ(candidates[1]["name"], "expression");
  const bool aware = candidates[1]["held_out_marker_rms_final"].get<double>() <
                     candidates[0]["held_out_marker_rms_final"].get<double>();
  EXPECT_EQ(report["choice"]["chosen"], aware ? "expression" : "rigid");
  // One summary, the choice's (its candidates' reports are part of it).
  EXPECT_NE(printed.find("Choose:\n"), std::string::npos) << printed;
  EXPECT_EQ(printed.find("Report:\n"), std::string::npos) << printed;
  EXPECT_NE(printed.find(aware ? "kept expression" : "kept rigid"), std::string::npos) << printed;

  const auto [rigid_printed, rigid] = retarget("rigid", " --choose-stabilisation false");
  const auto [aware_printed, outright] = retarget("aware", " --expression-stabilisation true");
  EXPECT_FALSE(rigid.contains("choice"));
  EXPECT_FALSE(outright.contains("choice"));
  // Without a choice the second branch is not run at all (the report times every node it ran).
  EXPECT_TRUE(report["timings_ms"].contains("ExpressionReport")) << report["timings_ms"].dump();
  EXPECT_TRUE(report["timings_ms"].contains("StabiliseHead"));
  for (const auto* one : {&rigid, &outright}) {
    EXPECT_FALSE((*one)["timings_ms"].contains("ExpressionReport")) << (*one)["timings_ms"].dump();
    EXPECT_FALSE((*one)["timings_ms"].contains("StabiliseHead"));
    EXPECT_TRUE((*one)["timings_ms"].contains("Match"));
  }
  EXPECT_EQ(read_file(out_ / "chosen" / "weights.csv"),
            read_file(out_ / (aware ? "aware" : "rigid") / "weights.csv"));
  EXPECT_NE(read_file(out_ / "rigid" / "weights.csv"), read_file(out_ / "aware" / "weights.csv"));
}

// case.json's fps keys the rigs too (rig.glb's animation, rig.fbx's curves), not only the source.
TEST_F(RunCommand, RetargetKeysTheRigsAtTheCaseRate) {
  const fs::path c = out_ / "case24";
  fs::create_directories(out_);
  fs::copy(sample_root() / "out" / "sample", c, fs::copy_options::recursive);
  write_file_atomically(c / "case.json", std::string("{\"fps\": 24}\n"));
  const Outcome o =
      run("retarget " + c.string() + " --frames 1-3 --quiet --out " + (out_ / "out").string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(read_file(out_ / "out" / "rig.glb").find("\"extras\":{\"fps\":24.0}"),
            std::string::npos);
  // rig.fbx's GlobalSettings row P: "CustomFrameRate", "double", "Number", "", 24.0: the
  // double follows three strings of 6, 6 and 0 characters (type byte and length each) and 'D'.
  const std::string fbx = read_file(out_ / "out" / "rig.fbx");
  const size_t row = fbx.find("CustomFrameRate");
  ASSERT_NE(row, std::string::npos);
  const size_t value = row + 15 + (1 + 4 + 6) * 2 + (1 + 4) + 1;
  ASSERT_EQ(fbx[value - 1], 'D');
  double rate = 0;
  std::memcpy(&rate, fbx.data() + value, sizeof rate);
  EXPECT_EQ(rate, 24.0);
}

// A relative --dense-mask is the working folder's file (as a shell user means it), not one beside
// the preset the command runs: the same weights as its absolute path, and not those of no mask.
TEST_F(RunCommand, RetargetReadsARelativeDenseMaskFromTheWorkingFolder) {
  const fs::path c = sample_root() / "out" / "sample";
  const fs::path work = out_ / "work";
  fs::create_directories(work);
  Eigen::VectorXd mask(read_obj(c / "target" / "neutral.obj").V.rows());
  for (Eigen::Index v = 0; v < mask.size(); ++v) mask[v] = v % 2 ? 0.0 : 1.0 + (v % 5) * 0.25;
  write_vertex_mask(work / "face.mask", mask);
  const std::string common = " --residuals dense --frames 1-5 --quiet --out ";
  const Outcome relative = run_in(work, "retarget " + c.string() + " --dense-mask face.mask" +
                                            common + (work / "relative").string());
  ASSERT_EQ(relative.code, 0) << relative.output;
  ASSERT_EQ(run("retarget " + c.string() + " --dense-mask " + (work / "face.mask").string() +
                common + (work / "absolute").string())
                .code,
            0);
  ASSERT_EQ(run("retarget " + c.string() + common + (work / "plain").string()).code, 0);
  const std::string weights = read_file(work / "relative" / "weights.csv");
  EXPECT_EQ(weights, read_file(work / "absolute" / "weights.csv"));
  EXPECT_NE(weights, read_file(work / "plain" / "weights.csv"));
  const Outcome missing = run_in(work, "retarget " + c.string() + " --dense-mask nowhere.mask" +
                                           common + (work / "missing").string());
  EXPECT_EQ(missing.code, 1) << missing.output;
  EXPECT_NE(missing.output.find("parameter 'dense_mask': " + (work / "nowhere.mask").string()),
            std::string::npos)
      << missing.output;
}

// Its options set the nodes' parameters (checked by their specs) and change the result.
TEST_F(RunCommand, RetargetOptionsSetNodeParameters) {
  const fs::path c = sample_root() / "out" / "sample";
  const Outcome none =
      run("retarget " + c.string() + " --strategy none --frames 1-20 --out " + out_.string());
  ASSERT_EQ(none.code, 0) << none.output;
  EXPECT_NE(none.output.find("facegraph retarget: [1]"), std::string::npos) << none.output;
  const auto report = nlohmann::json::parse(read_file(out_ / "report.json"));
  EXPECT_EQ(report["summary"]["shapes_added"], 0);
  EXPECT_EQ(report["options"]["strategy"], "none");

  Outcome bad = run("retarget " + c.string() + " --strategy sideways --out " + out_.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--strategy"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("per_frame"), std::string::npos) << bad.output;  // lists the choices
  bad = run("retarget " + c.string() + " --variance-kept 7 --out " + out_.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--variance-kept"), std::string::npos) << bad.output;
  fs::create_directories(out_ / "not_a_case");
  bad = run("retarget " + (out_ / "not_a_case").string() + " --out " + out_.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("no source animation"), std::string::npos) << bad.output;
  // The option docs are the node parameters' own.
  const Outcome help = run("retarget --help");
  EXPECT_NE(help.output.find("Shell Sculpt strategy"), std::string::npos) << help.output;
}

// Progress: a bar redrawn in place on a terminal (a pty from util-linux `script`), one line per
// finished node otherwise.
TEST_F(RunCommand, ProgressIsABarOnATerminalAndLinesOtherwise) {
  const std::string args =
      preset("base_retarget.json") + case_sets() + " --frames 1-5 --out " + out_.string();
  const Outcome piped = run(args);
  ASSERT_EQ(piped.code, 0) << piped.output;
  EXPECT_NE(piped.output.find("facegraph run: [1] "), std::string::npos) << piped.output;
  EXPECT_EQ(piped.output.find('\r'), std::string::npos) << piped.output;

  if (std::system("script --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "util-linux `script` is not installed (it provides the pseudo-terminal)";
  Outcome tty;
  const std::string command =
      "script -q -e -c \"" + kProgram.string() + " " + args + "\" /dev/null < /dev/null";
  FILE* p = ::popen(command.c_str(), "r");
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) tty.output.append(buf, n);
  const int status = ::pclose(p);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << tty.output;
  EXPECT_NE(tty.output.find("\r[##"), std::string::npos) << tty.output;
  EXPECT_NE(tty.output.find("\033[K"), std::string::npos) << tty.output;
  EXPECT_EQ(tty.output.find("facegraph run: [1] "), std::string::npos) << tty.output;
  EXPECT_NE(tty.output.find("done in"), std::string::npos) << tty.output;
}

// samples/smooth_rig.json: a rig refined by OpenSubdiv with every shape carried, as glTF and OBJ;
// a relative --set path is relative to the current folder.
TEST_F(RunCommand, SmoothRigPresetWritesTheSubdividedRig) {
  const fs::path target = sample_root() / "out" / "sample" / "target";
  const fs::path relative = fs::relative(target, fs::current_path());
  const Outcome o =
      run("run " + (kSamples / "smooth_rig.json").string() + " --set rig=" + relative.string() +
          " --set levels=1 --out " + out_.string());
  ASSERT_EQ(o.code, 0) << o.output;
  SubdivisionOptions options;
  options.levels = 1;
  const Rig expected = subdivide_rig(read_rig(target), options);
  const Rig obj = read_rig(out_ / "rig_smooth");
  EXPECT_EQ(obj.shape_names, expected.shape_names);
  ASSERT_EQ(obj.num_vertices(), expected.num_vertices());
  EXPECT_EQ(obj.neutral.V, expected.neutral.V);  // OBJ numbers are written exactly
  const Rig glb = read_gltf_rig(out_ / "rig_smooth.glb");
  EXPECT_EQ(glb.shape_names, expected.shape_names);
}

TEST_F(RunCommand, HelpOnEveryCommand) {
  for (const char* cmd : {"run", "validate", "nodes", "sample", "retarget", "batch"}) {
    const Outcome o = run(std::string(cmd) + " --help");
    EXPECT_EQ(o.code, 0) << cmd;
    EXPECT_NE(o.output.find("Usage"), std::string::npos) << o.output;
  }
  // Defaults show as typed (the shortest text that reads back as the number).
  const Outcome o = run("retarget --help");
  EXPECT_NE(o.output.find("default 0.1)"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("0000000000"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace fg
