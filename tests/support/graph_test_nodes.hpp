// Small numeric node types for the graph tests and benchmarks. Every compute() is logged by
// node name, so tests count computations instead of timing them.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "graph/registry.hpp"

namespace fg::graph::testing {

class ComputeLog {
 public:
  void record(const std::string& node) {
    std::lock_guard lock(mutex_);
    names_.push_back(node);
  }
  int count(const std::string& node) const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(std::count(names_.begin(), names_.end(), node));
  }
  int total() const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(names_.size());
  }
  std::vector<std::string> names() const {
    std::lock_guard lock(mutex_);
    return names_;
  }
  void clear() {
    std::lock_guard lock(mutex_);
    names_.clear();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> names_;
};

inline ComputeLog& compute_log() {
  static ComputeLog log;
  return log;
}

// Const: out = value.
class ConstNode : public Node {
 public:
  ConstNode() {
    add_output("out", "Double");
    add_param(ParamSpec::real("value", 0.0).describe("the constant"));
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    ctx.output("out", ctx.param_as<double>("value"));
  }
};

// Add: out = a + b (b optional, 0 when unwired).
class AddNode : public Node {
 public:
  AddNode() {
    add_input("a", "Double");
    add_input("b", "Double").optional = true;
    add_output("out", "Double");
    set_pass_through("a", "out");
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    const double b = ctx.has_input("b") ? ctx.input_as<double>("b") : 0.0;
    ctx.output("out", ctx.input_as<double>("a") + b);
  }
};

// Scale: out = in * factor.
class ScaleNode : public Node {
 public:
  ScaleNode() {
    add_input("in", "Double");
    add_output("out", "Double");
    add_param(ParamSpec::real("factor", 1.0).range(-1000, 1000));
    set_pass_through("in", "out");
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    ctx.output("out", ctx.input_as<double>("in") * ctx.param_as<double>("factor"));
  }
};

// Clamp: out = min(in, max): raising max above the input leaves the output unchanged.
class ClampNode : public Node {
 public:
  ClampNode() {
    add_input("in", "Double");
    add_output("out", "Double");
    add_param(ParamSpec::real("max", 100.0));
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    ctx.output("out", std::min(ctx.input_as<double>("in"), ctx.param_as<double>("max")));
  }
};

// Fail: throws when `fail` is on, else forwards.
class FailNode : public Node {
 public:
  FailNode() {
    add_input("in", "Double");
    add_output("out", "Double");
    add_param(ParamSpec::boolean("fail", true));
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    if (ctx.param_as<bool>("fail")) throw std::runtime_error("deliberate failure");
    ctx.set_output("out", ctx.input("in"));
  }
};

// Blob: a vector of `size` doubles equal to `value` (for cache-size tests).
class BlobNode : public Node {
 public:
  BlobNode() {
    add_output("out", "Doubles");
    add_param(ParamSpec::integer("size", 1000));
    add_param(ParamSpec::real("value", 0.0));
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    ctx.output("out", std::vector<double>(ctx.param_as<std::int64_t>("size"),
                                          ctx.param_as<double>("value")));
  }
};

// A gate the Slow node waits on: tests open it, or count how many Slow nodes are inside.
class Gate {
 public:
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }
  void reset() {
    std::lock_guard lock(mutex_);
    open_ = false;
    inside_ = 0;
  }
  // Registers one arrival, then waits until open, `quorum` arrivals, cancellation or timeout.
  // Returns false on timeout.
  bool arrive_and_wait(int quorum, const ComputeContext& ctx, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    ++inside_;
    changed_.notify_all();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!open_ && inside_ < quorum) {
      if (ctx.cancelled()) return true;
      if (changed_.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() +
                                                           std::chrono::milliseconds(5))) ==
              std::cv_status::timeout &&
          std::chrono::steady_clock::now() >= deadline)
        return false;
    }
    return true;
  }
  int inside() const {
    std::lock_guard lock(mutex_);
    return inside_;
  }
  // Blocks until at least n have arrived (or timeout); returns whether they did.
  bool wait_inside(int n, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return inside_ >= n; });
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool open_ = false;
  int inside_ = 0;
};

inline Gate& slow_gate() {
  static Gate gate;
  return gate;
}

struct Interval {
  std::string node;
  std::chrono::steady_clock::time_point start, end;
};

inline std::vector<Interval>& slow_intervals() {
  static std::vector<Interval> intervals;
  return intervals;
}
inline std::mutex& slow_intervals_mutex() {
  static std::mutex m;
  return m;
}

// Slow: waits at the gate until it opens or `quorum` Slow nodes are inside (so two parallel
// branches meet there), polling cancellation; then out = in + 1. Records its interval.
class SlowNode : public Node {
 public:
  SlowNode() {
    add_input("in", "Double");
    add_output("out", "Double");
    add_param(ParamSpec::integer("quorum", 1000));
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    const auto start = std::chrono::steady_clock::now();
    slow_gate().arrive_and_wait(static_cast<int>(ctx.param_as<std::int64_t>("quorum")), ctx,
                                std::chrono::seconds(3));
    ctx.report_progress(0.5);
    ctx.check_cancelled();
    const double out = ctx.input_as<double>("in") + 1;
    {
      std::lock_guard lock(slow_intervals_mutex());
      slow_intervals().push_back({ctx.node_name(), start, std::chrono::steady_clock::now()});
    }
    ctx.output("out", out);
  }
};

inline void register_test_nodes(Registry& registry) {
  registry.register_node<ConstNode>({"Const", "Test", 1, "a constant"});
  registry.register_node<AddNode>({"Add", "Test", 1, "a + b"});
  registry.register_node<ScaleNode>({"Scale", "Test", 2, "in * factor"});
  registry.register_node<ClampNode>({"Clamp", "Test", 1, "min(in, max)"});
  registry.register_node<FailNode>({"Fail", "Test", 1, "throws"});
  registry.register_node<BlobNode>({"Blob", "Test", 1, "a vector"});
  registry.register_node<SlowNode>({"Slow", "Test", 1, "waits at a gate"});
}

}  // namespace fg::graph::testing
