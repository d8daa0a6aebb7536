// The retarget nodes' parameters come from core's option table: every option is a parameter of a
// retarget node with the table's default, a parameter value reads back as the option, and every
// option takes part in the Supplement wire's hash (which NNLS Solve fit = auto and the report
// follow).
#include "nodes/option_params.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "graph/preset.hpp"

#include "core/retarget_options.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"
#include "tests/support/sample_graph.hpp"

namespace fg {
namespace {

const graph::ParamSpec* find_spec(const graph::Node& node, std::string_view name) {
  for (const graph::ParamSpec& spec : node.params())
    if (spec.name == name) return &spec;
  return nullptr;
}

TEST(OptionParams, EveryRetargetOptionIsANodeParameterWithTheStructsDefault) {
  const auto sculpt = testing::face_registry().create(nodes::kShellSculpt);
  const auto solve = testing::face_registry().create(nodes::kNnlsSolve);
  const auto compare = testing::face_registry().create(nodes::kPcaCompare);
  const auto match = testing::face_registry().create(nodes::kTpsMatch);
  const auto choose = testing::face_registry().create(nodes::kChooseRetarget);
  for (const RetargetOption& d : retarget_option_table()) {
    const graph::Node& node = d.group == RetargetStage::Match     ? *match
                              : d.group == RetargetStage::Compare ? *compare
                              : d.group == RetargetStage::Solve   ? *solve
                              : d.group == RetargetStage::Choose  ? *choose
                                                                  : *sculpt;
    const graph::ParamSpec* spec = find_spec(node, d.name);
    ASSERT_NE(spec, nullptr) << d.name;
    EXPECT_EQ(spec->default_value, nodes::to_param_value(d.default_value())) << d.name;
    EXPECT_EQ(nodes::to_option_value(spec->default_value, d.kind), d.default_value()) << d.name;
    if (d.group == RetargetStage::Solve) {
      EXPECT_NE(find_spec(*sculpt, d.name), nullptr) << d.name;
    }
  }
}

TEST(OptionParams, NamesTravelAsCommaSeparatedText) {
  const OptionValue names = std::vector<std::string>{"nose_tip", "left_eye"};
  EXPECT_EQ(nodes::to_param_value(names), graph::ParamValue(std::string("nose_tip,left_eye")));
  EXPECT_EQ(nodes::to_option_value(std::string(" nose_tip, left_eye ,"), OptionKind::Names), names);
}

TEST(OptionParams, EveryOptionTakesPartInTheSupplementHash) {
  auto hash = [](const RetargetOptions& o) {
    graph::Hasher h;
    graph::ValueTraits<nodes::SupplementInfo>::hash(h, {{}, o});
    return h.finish();
  };
  const graph::Hash128 defaults = hash({});
  for (const RetargetOption& d : retarget_option_table()) {
    RetargetOptions o;
    switch (d.kind) {
      case OptionKind::Bool:
        d.set(o, !std::get<bool>(d.default_value()));
        break;
      case OptionKind::Int:
        d.set(o, std::get<int>(d.default_value()) + 1);
        break;
      case OptionKind::Real:
        d.set(o, std::get<double>(d.default_value()) + 0.5);
        break;
      case OptionKind::Text:
      case OptionKind::File:
        d.set(o, std::string("other"));
        break;
      case OptionKind::Names:
        d.set(o, std::vector<std::string>{"other"});
        break;
      case OptionKind::Choice: {  // the first spelling that is not the default
        const std::string current = std::get<std::string>(d.default_value());
        for (std::string_view choice : d.choices)
          if (choice != current) {
            d.set(o, std::string(choice));
            break;
          }
        break;
      }
    }
    EXPECT_NE(hash(o), defaults) << d.name;
  }
}

// smoothing_hz's default became auto in version 2 of NNLS Solve and Shell Sculpt: a preset saved
// before, which meant frame by frame, still does; one saved now takes the default.
TEST(OptionParams, PresetsFromBeforeAutoSmoothingStayUnsmoothed) {
  for (const auto& [version, expected] : {std::pair{1, 0.0}, std::pair{2, kAutoSmoothing}}) {
    const std::string v = std::to_string(version);
    const std::string text = R"({"format_version": 1, "nodes": [
        {"name": "S", "type": "NNLS Solve", "type_version": )" +
                             v + R"(, "params": {}},
        {"name": "C", "type": "Shell Sculpt", "type_version": )" +
                             v + R"(, "params": {}}]})";
    const auto g = graph::load_preset(testing::face_registry(), text, "test");
    for (const char* node : {"S", "C"})
      EXPECT_EQ(std::get<double>(g->param(g->id(node), "smoothing_hz")), expected)
          << node << " at version " << version;
  }
}

}  // namespace
}  // namespace fg
