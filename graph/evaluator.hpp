// Pull-based evaluation: asking for outputs plans only the nodes they depend on (stopping at
// clean nodes whose outputs are still cached), runs ready nodes in parallel on an Executor, and
// caches every output under its content key. Errors are results, not exceptions.
#pragma once

#include <atomic>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "graph/cache.hpp"
#include "graph/cancel.hpp"
#include "graph/executor.hpp"
#include "graph/graph.hpp"

namespace fg::graph {

struct EvalResult {
  ValuePtr value;           // set when ok() and the request named an output
  std::string error;        // "Node.port: message" or "Node.port: upstream failed: Other"
  std::string failed_node;  // the node where the failure started
  std::string cause;        // that node's own error message
  bool cancelled = false;
  bool ok() const { return error.empty() && !cancelled; }
};

// What went wrong in a set of results, for people: each failure once, by its root cause (the
// failing node's own message, not each downstream "upstream failed"), in sorted order.
struct EvalFailures {
  std::set<std::string> causes;
  bool cancelled = false;  // some request was cancelled
  bool ok() const { return causes.empty() && !cancelled; }
};
EvalFailures failures_of(const std::vector<EvalResult>& results);

struct EvalCounters {
  std::uint64_t computed = 0;    // compute() calls
  std::uint64_t cache_hits = 0;  // nodes served by key from the cache (clean or re-keyed)
  std::uint64_t planned = 0;     // nodes visited by planning
};

class Evaluator {
 public:
  Evaluator(Graph& graph, Cache& cache, Executor& executor = default_executor());

  // Evaluates outputs ("Node.port" plugs). A plug naming a node with an empty port evaluates the
  // node for its effects (e.g. an export node with no outputs). Safe to call from any thread;
  // edits on the graph from other threads cancel it (the result then says cancelled).
  std::vector<EvalResult> evaluate(const std::vector<Plug>& outputs,
                                   const CancelToken& parent = {});
  EvalResult evaluate(const Plug& output, const CancelToken& parent = {});

  // Cancels the evaluations this evaluator is running now.
  void cancel();

  EvalCounters counters() const;
  void reset_counters();

  Graph& graph() const { return graph_; }
  Cache& cache() const { return cache_; }
  Executor& executor() const { return executor_; }

 private:
  Graph& graph_;
  Cache& cache_;
  Executor& executor_;
  std::mutex tokens_mutex_;
  std::vector<CancelToken> tokens_;
  std::atomic<std::uint64_t> computed_{0}, hits_{0}, planned_{0};
};

}  // namespace fg::graph
