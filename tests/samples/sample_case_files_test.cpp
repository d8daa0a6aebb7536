// The sample case on disk: written through write_sample_case, read back through fg::read_case,
// the ground truth still holds and the manifest records the generator and the missing shapes.
// CTest runs every TEST as its own process, possibly in parallel: each works in a folder of its
// own (named with its process id).
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/obj.hpp"
#include "core/io/retarget_case.hpp"
#include "core/io/weights.hpp"
#include "samples/face_animation.hpp"
#include "samples/sample_case.hpp"

namespace {

namespace fs = std::filesystem;

class SampleCaseFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(FACEGRAPH_BINARY_DIR) / "tests" /
                        ("samples_case_files_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    fg::samples::SampleOptions options;
    options.seed = 5;
    options.frames = 12;  // enough for the checks, quick to write
    sample_ = new fg::samples::SampleCase(fg::samples::make_sample_case(options));
    files_ = new fg::samples::SampleCaseFiles(fg::samples::write_sample_case(*dir_, *sample_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete files_;
    delete sample_;
    delete dir_;
  }
  static fs::path* dir_;
  static fg::samples::SampleCase* sample_;
  static fg::samples::SampleCaseFiles* files_;
};

fs::path* SampleCaseFiles::dir_ = nullptr;
fg::samples::SampleCase* SampleCaseFiles::sample_ = nullptr;
fg::samples::SampleCaseFiles* SampleCaseFiles::files_ = nullptr;

TEST_F(SampleCaseFiles, WritesTheDesignLayout) {
  for (const fs::path& p :
       {files_->source_neutral, files_->target_neutral, files_->regions, files_->markers,
        files_->truth_weights, files_->manifest, files_->source_frames / "frame_0001.obj",
        files_->source_frames / "frame_0012.obj", files_->truth_frames / "frame_0012.obj",
        files_->target_shapes / "jawOpen.obj", files_->truth_shapes / "mouthPucker.obj"})
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
  EXPECT_FALSE(fs::exists(files_->target_shapes / "mouthPucker.obj"))
      << "the target rig must lack the missing shapes";
}

TEST_F(SampleCaseFiles, ReadsBackAndTheGroundTruthHoldsFromDisk) {
  const fg::RetargetCase c = fg::read_case(*dir_);
  ASSERT_TRUE(c.source_neutral);
  ASSERT_TRUE(c.truth);
  EXPECT_EQ(c.source.num_frames(), 12);
  EXPECT_EQ(c.markers.size(), 54);
  EXPECT_EQ(c.target.num_shapes(), sample_->target_rig.num_shapes());
  EXPECT_EQ(c.target.regions.names, (std::vector<std::string>{"upper", "lower"}));

  // Target neutral + Σ w·delta over every shape (the target's own missing shapes from
  // truth/shapes) with the weights from truth/weights.csv equals the stored truth frames.
  const fg::Weights w = fg::read_weights_csv(files_->truth_weights);
  ASSERT_EQ(w.num_frames(), 12);
  fg::Rig full = c.target;
  for (const std::string& name : sample_->missing_shapes)
    full.add_shape_positions(name, fg::read_obj(files_->truth_shapes / (name + ".obj")).V, name);
  ASSERT_EQ(full.num_shapes(), w.num_shapes());
  double worst = 0.0;
  for (int f = 0; f < w.num_frames(); ++f) {
    fg::Positions expected = full.neutral.V;
    for (int k = 0; k < w.num_shapes(); ++k) {
      const int r = full.find_shape(w.shape_names[size_t(k)]);
      ASSERT_GE(r, 0) << w.shape_names[size_t(k)];
      expected += w.W(f, k) * full.deltas[size_t(r)];
    }
    worst = std::max(worst, (expected - c.truth->frames[size_t(f)]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  // And the source frames on disk are the in-memory ones (OBJ written at max_digits10).
  for (int f = 0; f < 12; ++f)
    EXPECT_EQ(
        (c.source.frames[size_t(f)] - sample_->source.frames[size_t(f)]).cwiseAbs().maxCoeff(),
        0.0);
}

TEST_F(SampleCaseFiles, ManifestRecordsSeedShapesAndMissingPeaks) {
  const nlohmann::json j = nlohmann::json::parse(fg::read_file(files_->manifest));
  EXPECT_EQ(j.at("seed").get<int>(), 5);
  EXPECT_EQ(j.at("frames").get<int>(), 12);
  EXPECT_EQ(j.at("source").at("shapes").size(), size_t(sample_->source_rig.num_shapes()));
  EXPECT_EQ(j.at("target").at("shapes").size(), size_t(sample_->target_rig.num_shapes()));
  EXPECT_TRUE(j.at("source").at("proportions").contains("nose_length"));
  const auto& missing = j.at("missing_shapes");
  ASSERT_EQ(missing.size(), sample_->missing_shapes.size());
  const fg::Weights w = fg::read_weights_csv(files_->truth_weights);
  for (const auto& entry : missing) {
    const int k = w.find_shape(entry.at("name").get<std::string>());
    ASSERT_GE(k, 0);
    for (const auto& peak : entry.at("peaks")) {
      const int frame = peak.at("frame").get<int>();
      EXPECT_NEAR(w.W(frame - 1, k), peak.at("weight").get<double>(), 1e-12);
      EXPECT_GE(w.W(frame - 1, k), 0.5);
    }
    for (const auto& frame : entry.at("frames_used")) EXPECT_GT(w.W(frame.get<int>() - 1, k), 0.0);
  }
  const auto& rows = j.at("source_weights").at("weights");
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[3][2].get<double>(), w.W(3, 2));
}

TEST_F(SampleCaseFiles, UnwritableFolderIsAnInputErrorNamingIt) {
  const fs::path blocker = *dir_ / "sample.json";  // a file where a folder is needed
  try {
    fg::samples::write_sample_case(blocker / "case", *sample_);
    FAIL() << "expected an InputError";
  } catch (const fg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample.json"), std::string::npos) << e.what();
  }
}

TEST(SampleCaseRewrite, ReplacesAnEarlierSampleAndRefusesAForeignFolder) {
  const fs::path dir = fs::path(FACEGRAPH_BINARY_DIR) / "tests" /
                       ("samples_case_rewrite_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fg::samples::SampleOptions options;
  options.frames = 6;
  fg::samples::write_sample_case(dir, fg::samples::make_sample_case(options));
  options.frames = 3;  // a shorter animation: frames 4-6 of the first must not survive
  fg::samples::write_sample_case(dir, fg::samples::make_sample_case(options));
  EXPECT_FALSE(fs::exists(dir / "source" / "frames" / "frame_0004.obj"));
  EXPECT_EQ(fg::read_case(dir).source.num_frames(), 3);
  fs::remove_all(dir);

  fs::create_directories(dir);
  fg::write_file_atomically(dir / "notes.txt", std::string("someone else's\n"));
  try {
    fg::samples::write_sample_case(dir, fg::samples::make_sample_case(options));
    FAIL() << "expected an InputError";
  } catch (const fg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  fs::remove_all(dir);
}

}  // namespace
