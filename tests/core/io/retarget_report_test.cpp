// The files `facegraph retarget` writes: the augmented rig, weights CSVs that read back exactly,
// a JSON report whose figures are the result's, and the summary table.
#include "core/io/retarget_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/rig.hpp"
#include "core/io/weights.hpp"
#include "tests/support/synthetic_retarget_case.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

TEST(RetargetReport, OutputsRoundTripAndAgreeWithTheResult) {
  const testing::SyntheticRetargetCase s = testing::synthetic_retarget_case({12, 30, 2, false});
  RetargetOptions o;
  o.residuals = ResidualMode::Dense;
  const RetargetResult r = retarget(s.c, o);
  ASSERT_FALSE(r.added.empty());
  testing::TempFolder dir;
  write_retarget_outputs(dir.path() / "out", r, o, 30.0);

  const Weights w = read_weights_csv(dir.path() / "out" / "weights.csv");
  EXPECT_EQ(w.shape_names, r.target.shape_names);
  EXPECT_EQ(w.frame_numbers, r.weights.frame_numbers);
  EXPECT_EQ(w.W, r.weights.W);
  EXPECT_EQ(read_weights_csv(dir.path() / "out" / "weights_base.csv").W, r.base_weights.W);

  const Rig rig = read_rig(dir.path() / "out" / "rig");
  EXPECT_EQ(rig.num_shapes(), r.target.num_shapes());
  const int k = rig.find_shape(r.added[0].name);
  ASSERT_GE(k, 0);
  const int mine = r.target.find_shape(r.added[0].name);
  EXPECT_LT((rig.deltas[static_cast<size_t>(k)] - r.target.deltas[static_cast<size_t>(mine)])
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "rig.glb"));

  const auto j = nlohmann::json::parse(read_file(dir.path() / "out" / "report.json"));
  EXPECT_EQ(j["format_version"], 1);
  EXPECT_EQ(j["options"]["residuals"], "dense");
  EXPECT_EQ(j["summary"]["shapes_added"], r.added.size());
  EXPECT_DOUBLE_EQ(j["summary"]["marker_rms_final"]["mean"].get<double>(),
                   summarize(r, ErrorKind::MarkerFinal).mean);
  EXPECT_DOUBLE_EQ(j["summary"]["surface_rms_base"]["worst"].get<double>(),
                   summarize(r, ErrorKind::SurfaceBase).worst);
  ASSERT_EQ(j["frames"].size(), r.frames.size());
  EXPECT_DOUBLE_EQ(j["frames"][3]["surface_final"]["rms"].get<double>(),
                   r.frames[3].surface_final->rms);
  EXPECT_EQ(j["added_shapes"][0]["name"], r.added[0].name);
  EXPECT_EQ(j["regions"].size(), 2u);
  EXPECT_FALSE(j["timings_ms"].empty());

  const std::string table = retarget_summary_table(r);
  EXPECT_NE(table.find("base"), std::string::npos);
  EXPECT_NE(table.find("supplemental"), std::string::npos);
  EXPECT_NE(table.find(r.added[0].name), std::string::npos);
}

TEST(RetargetReport, NoTruthNoSurfaceFigures) {
  testing::SyntheticRetargetCase s = testing::synthetic_retarget_case({8, 12, 2, false});
  s.c.truth.reset();
  const RetargetResult r = retarget(s.c);
  EXPECT_FALSE(r.has_truth);
  const auto j = nlohmann::json::parse(retarget_report_json(r, {}));
  EXPECT_FALSE(j["summary"].contains("surface_rms_base"));
  EXPECT_FALSE(j["frames"][0].contains("surface_base"));
  EXPECT_EQ(retarget_summary_table(r).find("surface"), std::string::npos);
  EXPECT_THROW(summarize(r, ErrorKind::SurfaceFinal), InputError);
}

}  // namespace
}  // namespace fg
