// Small real node types for the editor tests: numbers, a sum, a slow stage that honours
// cancellation and reports progress, and one node with every kind of parameter.
#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "graph/node.hpp"
#include "graph/registry.hpp"

namespace fg::ui::testing {

class NumberNode : public graph::Node {
 public:
  NumberNode() {
    add_output("out", "Double");
    add_param(graph::ParamSpec::real("value", 1.0).range(-100, 100).describe("the number"));
  }
  void compute(graph::ComputeContext& ctx) const override {
    ctx.output("out", ctx.param_as<double>("value"));
  }
};

class AddNode : public graph::Node {
 public:
  AddNode() {
    add_input("a", "Double");
    add_input("b", "Double").optional = true;
    add_output("sum", "Double");
    set_pass_through("a", "sum");
  }
  void compute(graph::ComputeContext& ctx) const override {
    const double b = ctx.has_input("b") ? ctx.input_as<double>("b") : 0.0;
    ctx.output("sum", ctx.input_as<double>("a") + b);
  }
};

// Sleeps `milliseconds` in small steps, checking for cancellation and reporting progress.
class SlowNode : public graph::Node {
 public:
  SlowNode() {
    add_input("in", "Double");
    add_output("out", "Double");
    add_param(graph::ParamSpec::integer("milliseconds", 2000).range(0, 60000));
    set_pass_through("in", "out");
  }
  void compute(graph::ComputeContext& ctx) const override {
    const auto total = ctx.param_as<std::int64_t>("milliseconds");
    for (std::int64_t t = 0; t < total; t += 5) {
      ctx.check_cancelled();
      ctx.report_progress(static_cast<double>(t) / static_cast<double>(total));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ctx.output("out", ctx.input_as<double>("in"));
  }
};

// One parameter of every kind, for the attribute editor.
class KnobsNode : public graph::Node {
 public:
  KnobsNode() {
    add_output("out", "Double");
    add_param(graph::ParamSpec::boolean("flag", false).describe("a switch"));
    add_param(graph::ParamSpec::integer("count", 3).range(0, 10).describe("how many"));
    add_param(graph::ParamSpec::real("gain", 0.5).range(0, 2).describe("how much").hint("slider"));
    add_param(graph::ParamSpec::real("free", 0.0).describe("no range"));
    add_param(graph::ParamSpec::choice("mode", {"fast", "exact", "auto"}, "auto").describe("mode"));
    add_param(graph::ParamSpec::text("label", "hello").describe("a label"));
    add_param(graph::ParamSpec::path("file", "in.obj").describe("an input").hint("file:*.obj"));
    add_param(graph::ParamSpec::reals("colour", {0.1, 0.2, 0.3}).describe("rgb"));
  }
  void compute(graph::ComputeContext& ctx) const override {
    ctx.output("out", ctx.param_as<double>("gain"));
  }
};

// Writes its input as text to `path` (an output parameter: relative paths go under the
// document's output folder) and outputs the path it wrote.
class WriteNode : public graph::Node {
 public:
  WriteNode() {
    add_input("in", "Double");
    add_output("path", "String");
    add_param(graph::ParamSpec::text("path", "number.txt").hint("file:save").writes_file());
  }
  void compute(graph::ComputeContext& ctx) const override {
    const std::filesystem::path path = ctx.param_as<std::string>("path");
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << ctx.input_as<double>("in");
    ctx.output("path", path.string());
  }
};

inline const graph::Registry& test_registry() {
  static const graph::Registry* registry = [] {
    auto* r = new graph::Registry;
    r->register_node<NumberNode>({"Number", "Test", 1, "a constant"});
    r->register_node<AddNode>({"Add", "Test", 1, "a + b"});
    r->register_node<SlowNode>({"Slow", "Test", 1, "takes its time"});
    r->register_node<KnobsNode>({"Knobs", "Test", 1, "every parameter kind"});
    r->register_node<WriteNode>({"Write", "Output", 1, "writes a number"});
    return r;
  }();
  return *registry;
}

}  // namespace fg::ui::testing
