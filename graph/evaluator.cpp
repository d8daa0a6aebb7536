#include "graph/evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "graph/graph_impl.hpp"

namespace fg::graph {
namespace {

struct Link {
  int task = -1;
  int output = 0;
};

// One node of one evaluation: a snapshot of what the graph said when planning, then results.
struct Task {
  NodeId id = kNoNode;
  std::string name;
  std::shared_ptr<const Node> node;
  std::vector<ParamValue> params;
  bool enabled = true;
  ValuePtr external;
  std::string output_dir;                  // the graph's, for nodes that write files
  std::vector<std::optional<Link>> links;  // per declared input
  std::vector<int> dependents;
  std::atomic<int> pending{0};
  bool resolved = false;  // answered at planning time (clean and cached, or clean and failed)

  std::vector<ValuePtr> outputs;
  std::vector<Hash128> keys;  // per output; a node without outputs has one "done" key
  std::string error, failed_node, cause;
  bool cancelled = false;
  std::optional<CookStats> cooked;  // set when compute() ran (cooks counted on commit)
  bool cache_hit = false;           // outputs found under the fresh keys
};

// What a node without outputs caches under its key to say "ran for these inputs".
const ValuePtr& done_marker() {
  static const ValuePtr marker = make_value<bool>(true);
  return marker;
}

std::string blame(const Task& t, const std::string& port) {
  return port.empty() ? t.name : t.name + "." + port;
}

std::string node_blame(const Task& t) {
  const auto& outs = t.node->outputs();
  return outs.size() == 1 ? blame(t, outs[0].name) : t.name;
}

// Size and modification time of a tracked input file, or of every file under a tracked folder
// (an OBJ sequence, a rig folder), in path order. Nothing for a path that does not exist: the node
// reports that itself.
void hash_file_stamp(Hasher& h, const ParamValue& value) {
  namespace fs = std::filesystem;
  const auto* path = std::get_if<std::string>(&value);
  if (!path || path->empty()) return;
  const auto stamp = [&h](const fs::path& file) {
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) return;
    const auto time = fs::last_write_time(file, ec);
    if (ec) return;
    h.u64(size).i64(static_cast<std::int64_t>(time.time_since_epoch().count()));
  };
  std::error_code ec;
  if (!fs::is_directory(*path, ec)) {
    stamp(*path);
    return;
  }
  std::vector<fs::path> files;
  for (fs::recursive_directory_iterator it(*path, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) files.push_back(it->path());
  std::sort(files.begin(), files.end());
  h.u64(files.size());
  for (const fs::path& file : files) {
    h.string(file.lexically_relative(*path).generic_string());
    stamp(file);
  }
}

// Whether `file` exists, and its bytes (Node::implied_input_files).
void hash_file_content(Hasher& h, const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  h.boolean(static_cast<bool>(in));
  if (!in) return;
  std::ostringstream content;
  content << in.rdbuf();
  h.string(content.str());
}

ParamValue resolve_path(const ParamValue& value, const std::string& base_dir) {
  const auto* text = std::get_if<std::string>(&value);
  if (!text || text->empty() || base_dir.empty()) return value;
  const std::filesystem::path p(*text);
  if (p.is_absolute()) return value;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

// Proof that the graph's mutex is held (Blender's LockedNode, for the whole graph): what reads or
// writes the graph's node records takes one, and one is only made by locking.
class LockedGraph {
 public:
  explicit LockedGraph(Graph::Impl& impl) : impl_(impl), lock_(impl.mutex) {}
  LockedGraph(const LockedGraph&) = delete;
  LockedGraph& operator=(const LockedGraph&) = delete;
  Graph::Impl& impl() const { return impl_; }

 private:
  Graph::Impl& impl_;
  std::lock_guard<std::mutex> lock_;
};

// Keeps an evaluation's cancel token in a list guarded by a mutex, where Evaluator::cancel() and
// graph edits find it, for as long as it lives.
class ScopedCancelToken {
 public:
  ScopedCancelToken(std::mutex& mutex, std::vector<CancelToken>& list, CancelToken token)
      : mutex_(mutex), list_(list), token_(std::move(token)) {
    std::lock_guard lock(mutex_);
    list_.push_back(token_);
  }
  // In the graph's list of running evaluations, while planning holds its lock.
  ScopedCancelToken(const LockedGraph& locked, CancelToken token)
      : mutex_(locked.impl().mutex), list_(locked.impl().running), token_(std::move(token)) {
    list_.push_back(token_);
  }
  ScopedCancelToken(const ScopedCancelToken&) = delete;
  ScopedCancelToken& operator=(const ScopedCancelToken&) = delete;
  ~ScopedCancelToken() {
    std::lock_guard lock(mutex_);
    std::erase_if(list_, [&](const CancelToken& t) { return t.same_as(token_); });
  }

 private:
  std::mutex& mutex_;
  std::vector<CancelToken>& list_;
  CancelToken token_;
};

struct Counters {
  std::atomic<std::uint64_t>& computed;
  std::atomic<std::uint64_t>& hits;
  std::atomic<std::uint64_t>& planned;
};

// One call of Evaluator::evaluate. Plan, under the graph lock: a task per node the requests need,
// a snapshot of its parameters and wires. Run, on the executor, each task once its inputs are
// done: gather inputs, key, probe the cache, compute, check outputs, store; then commit it to the
// graph. Answer each request from its task.
class Evaluation {
 public:
  Evaluation(Graph::Impl& impl, Cache& cache, Executor& executor, Counters counters,
             CancelToken token)
      : impl_(impl),
        cache_(cache),
        executor_(executor),
        counters_(counters),
        token_(std::move(token)) {}

  std::vector<EvalResult> run(const std::vector<Plug>& requests) {
    std::vector<EvalResult> results(requests.size());
    std::optional<ScopedCancelToken> running;
    {
      const LockedGraph locked(impl_);
      running.emplace(locked, token_);
      generation_ = locked.impl().generation;
      plan(locked, requests, results);
    }
    run_tasks();
    running.reset();
    for (std::size_t q = 0; q < requests.size(); ++q)
      if (results[q].error.empty()) results[q] = answer(requests[q]);
    return results;
  }

 private:
  // --- plan ---

  void plan(const LockedGraph& locked, const std::vector<Plug>& requests,
            std::vector<EvalResult>& results) {
    for (std::size_t q = 0; q < requests.size(); ++q) {
      if (!locked.impl().records.count(requests[q].node)) {
        results[q].error = "no node with id " + std::to_string(requests[q].node);
        continue;
      }
      task_for(locked, requests[q].node);
      while (!to_expand_.empty()) {
        const int ti = to_expand_.back();
        to_expand_.pop_back();
        link_inputs(locked, ti);
      }
    }
  }

  // The task of node `id`, made on first use: resolved at once when the node is clean with its
  // outputs cached (or clean and failed), else queued for its inputs to be linked.
  int task_for(const LockedGraph& locked, NodeId id) {
    if (auto it = index_.find(id); it != index_.end()) return it->second;
    const NodeRecord& r = locked.impl().record(id);
    auto t = std::make_unique<Task>();
    t->id = id;
    t->name = r.name;
    t->node = r.node;
    t->outputs.resize(r.node->outputs().size());
    if (r.clean && !r.error.empty()) {
      t->resolved = true;
      t->error = r.error;
      t->failed_node = r.failed_node;
      t->cause = r.cause;
    } else if (r.clean) {
      t->keys = r.output_keys;
      bool all_cached = true;
      for (std::size_t o = 0; o < t->outputs.size() && all_cached; ++o) {
        if (r.output_keys[o].is_zero()) continue;  // output not produced (disabled node)
        t->outputs[o] = cache_.find(r.output_keys[o]);
        all_cached = t->outputs[o] != nullptr;
      }
      if (t->outputs.empty()) all_cached = cache_.find(r.output_keys.front()) != nullptr;
      t->resolved = all_cached;
      if (all_cached) counters_.hits.fetch_add(1, std::memory_order_relaxed);
    }
    if (!t->resolved) {
      t->params = r.params;
      for (std::size_t p = 0; p < t->params.size(); ++p) {
        const ParamSpec& spec = r.node->params()[p];
        if (spec.output_file)
          t->params[p] = resolve_path(t->params[p], locked.impl().output_dir);
        else if (spec.kind == ParamKind::Path)
          t->params[p] = resolve_path(t->params[p], locked.impl().base_dir);
      }
      t->enabled = r.enabled;
      t->external = r.external;
      if (r.node->writes_files()) t->output_dir = locked.impl().output_dir;
      t->links.resize(r.inputs.size());
      to_expand_.push_back(static_cast<int>(tasks_.size()));
    }
    counters_.planned.fetch_add(1, std::memory_order_relaxed);
    tasks_.push_back(std::move(t));
    index_.emplace(id, static_cast<int>(tasks_.size()) - 1);
    return static_cast<int>(tasks_.size()) - 1;
  }

  // Task `ti`'s wires, to the tasks of their sources (each waits for the unresolved ones).
  void link_inputs(const LockedGraph& locked, int ti) {
    const NodeRecord& r = locked.impl().record(tasks_[ti]->id);
    for (std::size_t i = 0; i < r.inputs.size(); ++i) {
      if (!r.inputs[i]) continue;
      const int si = task_for(locked, r.inputs[i]->node);
      tasks_[ti]->links[i] = Link{si, r.inputs[i]->output};
      if (!tasks_[si]->resolved) {
        tasks_[si]->dependents.push_back(ti);
        tasks_[ti]->pending.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }

  // --- run: each finished task releases its dependents ---

  void run_tasks() {
    std::unique_ptr<TaskGroup> group = executor_.make_group();
    // The ready tasks are chosen before any runs: once one runs, it may bring a dependent's
    // pending count to 0 and spawn it itself, and spawning that dependent here too would run it
    // twice (its second run would release its own dependents early).
    std::vector<int> ready;
    for (std::size_t ti = 0; ti < tasks_.size(); ++ti)
      if (!tasks_[ti]->resolved && tasks_[ti]->pending.load(std::memory_order_relaxed) == 0)
        ready.push_back(static_cast<int>(ti));
    TaskGroup& g = *group;
    for (int ti : ready) g.spawn([this, &g, ti] { run_task(ti, g); });
    g.wait();
  }

  void run_task(int ti, TaskGroup& group) {
    Task& t = *tasks_[ti];
    execute(t);
    commit(t);
    for (int d : t.dependents)
      if (tasks_[d]->pending.fetch_sub(1, std::memory_order_acq_rel) == 1)
        group.spawn([this, &group, d] { run_task(d, group); });
  }

  void execute(Task& t) {
    const std::vector<ValuePtr> inputs = gather_inputs(t);
    if (t.cancelled || !t.error.empty()) return;
    key(t, inputs);
    if (!t.enabled) return bypass(t, inputs);
    if (probe_cache(t)) return;
    compute(t, inputs);
    check_outputs(t);
    store(t);
  }

  // The values on t's wires; an upstream failure or cancellation (or this evaluation's) instead
  // marks t.
  std::vector<ValuePtr> gather_inputs(Task& t) const {
    std::vector<ValuePtr> inputs(t.links.size());
    for (std::size_t i = 0; i < t.links.size() && t.error.empty() && !t.cancelled; ++i) {
      if (!t.links[i]) continue;
      const Task& src = *tasks_[t.links[i]->task];
      const std::string& port = t.node->inputs()[i].name;
      if (src.cancelled) {
        t.cancelled = true;
      } else if (!src.error.empty()) {
        t.error = blame(t, port) + ": upstream failed: " + src.failed_node;
        t.failed_node = src.failed_node;
        t.cause = src.cause.empty() ? src.error : src.cause;
      } else if (!(inputs[i] = src.outputs[t.links[i]->output])) {
        t.error = blame(t, port) + ": upstream output '" + src.name + "." +
                  src.node->outputs()[t.links[i]->output].name + "' was not produced";
        t.failed_node = t.name;
      }
    }
    if (!t.cancelled && t.error.empty() && token_.cancelled()) t.cancelled = true;
    return inputs;
  }

  // t.keys: per output, the content key of (type, version, enabled, parameters, tracked files,
  // the instance's own hash, the external value, the input values).
  static void key(Task& t, const std::vector<ValuePtr>& inputs) {
    const Node& node = *t.node;
    Hasher h;
    h.string(node.type_info().name).i64(node.type_info().version).boolean(t.enabled);
    if (t.enabled) {
      for (std::size_t p = 0; p < t.params.size(); ++p) {
        const ParamSpec& spec = node.params()[p];
        h.string(spec.name);
        hash_param(h, t.params[p]);
        if (spec.kind == ParamKind::Path && spec.stamp_file) hash_file_stamp(h, t.params[p]);
      }
      node.hash_instance(h);
      for (const std::string& file : node.implied_input_files(t.params)) hash_file_content(h, file);
      if (node.writes_files()) h.string(t.output_dir);
      if (t.external) h.hash(t.external->hash());
    }
    for (const ValuePtr& in : inputs) in ? h.hash(in->hash()) : h.u64(0);
    const Hash128 node_key = h.finish();
    t.keys.assign(std::max<std::size_t>(1, t.outputs.size()), Hash128{});
    for (std::size_t o = 0; o < t.keys.size(); ++o)
      t.keys[o] = Hasher().hash(node_key).u64(o).finish();
  }

  // A disabled node forwards its pass-through input and produces nothing else.
  void bypass(Task& t, const std::vector<ValuePtr>& inputs) {
    const Node& node = *t.node;
    const auto [in, out] = *node.pass_through();
    if (!inputs[in]) {
      t.error = blame(t, node.inputs()[in].name) +
                ": node is disabled and its pass-through input is not connected";
      t.failed_node = t.name;
      return;
    }
    t.outputs[out] = inputs[in];
    for (std::size_t o = 0; o < t.outputs.size(); ++o)
      if (static_cast<int>(o) != out) t.keys[o] = Hash128{};
    cache_.insert(t.keys[out], t.outputs[out]);
  }

  // Whether every output is already cached under its key (then t has them).
  bool probe_cache(Task& t) {
    bool all_cached = true;
    for (std::size_t o = 0; o < t.outputs.size() && all_cached; ++o)
      all_cached = (t.outputs[o] = cache_.find(t.keys[o])) != nullptr;
    if (t.outputs.empty()) all_cached = cache_.find(t.keys[0]) != nullptr;
    if (all_cached) {
      counters_.hits.fetch_add(1, std::memory_order_relaxed);
      t.cache_hit = true;
      return true;
    }
    std::fill(t.outputs.begin(), t.outputs.end(), nullptr);
    return false;
  }

  void compute(Task& t, const std::vector<ValuePtr>& inputs) {
    mark_computing(t.id);
    notify_state(t.id, NodeState::Computing);
    counters_.computed.fetch_add(1, std::memory_order_relaxed);
    const Node& node = *t.node;
    ComputeContext::Bindings b;
    b.node = &node;
    b.node_name = &t.name;
    b.inputs = &inputs;
    b.params = &t.params;
    b.outputs = &t.outputs;
    b.external = &t.external;
    b.cancel = token_;
    b.progress = [this, id = t.id](double f) {
      impl_.notify([&](GraphObserver& o) { o.node_progress(id, f); });
    };
    b.cache = &cache_;
    b.executor = &executor_;
    b.upstream_cooks = [this, id = t.id] { return upstream_cooks(id); };
    b.output_dir = &t.output_dir;
    ComputeContext ctx(std::move(b));
    const auto start = std::chrono::steady_clock::now();
    try {
      node.compute(ctx);
    } catch (const Cancelled&) {
      t.cancelled = true;
    } catch (const PortError& e) {
      t.error = blame(t, e.port()) + ": " + e.what();
    } catch (const std::exception& e) {
      t.error = node_blame(t) + ": " + e.what();
    } catch (...) {
      t.error = node_blame(t) + ": unknown exception";
    }
    CookStats cooked;
    cooked.cook_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (t.error.empty())
      for (const ValuePtr& out : t.outputs) cooked.output_bytes += out ? out->byte_size() : 0;
    t.cooked = cooked;
  }

  // The recorded cooks of every node upstream of `id`, in graph order. Upstream tasks have
  // committed before `id` runs, so their records hold this evaluation's figures.
  std::vector<NodeCook> upstream_cooks(NodeId id) const {
    const LockedGraph locked(impl_);
    const Graph::Impl& g = locked.impl();
    std::unordered_set<NodeId> seen;
    std::vector<NodeId> stack{id};
    while (!stack.empty()) {
      const NodeRecord& r = g.record(stack.back());
      stack.pop_back();
      for (const std::optional<SourceRef>& in : r.inputs)
        if (in && seen.insert(in->node).second) stack.push_back(in->node);
    }
    std::vector<NodeCook> cooks;
    for (NodeId n : g.order) {
      if (!seen.count(n)) continue;
      const NodeRecord& r = g.record(n);
      cooks.push_back({r.name, r.node->type_info().name, r.cook});
    }
    return cooks;
  }

  // Recorded, not only announced: Graph::state() says Computing while it runs, and a run
  // cancelled part-way is put back to Dirty by commit().
  void mark_computing(NodeId id) {
    const LockedGraph locked(impl_);
    Graph::Impl& g = locked.impl();
    if (auto it = g.records.find(id); it != g.records.end() && g.generation == generation_)
      it->second.state = NodeState::Computing;
  }

  // Every declared output set, with its declared type.
  static void check_outputs(Task& t) {
    const Node& node = *t.node;
    for (std::size_t o = 0; o < t.outputs.size() && t.error.empty() && !t.cancelled; ++o) {
      const PortSpec& spec = node.outputs()[o];
      if (!t.outputs[o]) {
        t.error = blame(t, spec.name) + ": compute() did not set this output";
      } else if (spec.type != kAnyType && t.outputs[o]->type() != spec.type) {
        t.error = blame(t, spec.name) + ": compute() produced " +
                  std::string(t.outputs[o]->type()) + ", declared " + spec.type;
      }
    }
  }

  // A computed task's outputs into the cache; a failed one keeps none.
  void store(Task& t) {
    if (!t.error.empty()) {
      t.failed_node = t.name;
      std::fill(t.outputs.begin(), t.outputs.end(), nullptr);
      return;
    }
    if (t.cancelled) return;
    if (t.outputs.empty()) cache_.insert(t.keys[0], done_marker());
    for (std::size_t o = 0; o < t.outputs.size(); ++o) cache_.insert(t.keys[o], t.outputs[o]);
  }

  // The task's outcome into its node record: clean (or failed) with its keys, unless the graph
  // was edited since planning or the task was cancelled (then a Computing node goes back).
  void commit(Task& t) {
    NodeState state = NodeState::Dirty;
    {
      const LockedGraph locked(impl_);
      Graph::Impl& g = locked.impl();
      auto it = g.records.find(t.id);
      if (t.cancelled || g.generation != generation_ || it == g.records.end()) {
        if (it == g.records.end() || it->second.state != NodeState::Computing) return;
        state = it->second.clean ? NodeState::Clean : NodeState::Dirty;
        it->second.state = state;
      } else {
        NodeRecord& r = it->second;
        r.clean = true;
        r.output_keys = t.error.empty() ? t.keys : std::vector<Hash128>{};
        r.error = t.error;
        r.failed_node = t.failed_node;
        r.cause = t.cause;
        r.state = state = t.error.empty() ? NodeState::Clean : NodeState::Failed;
        if (t.cooked) {
          const std::uint64_t cooks = r.cook.cooks + 1;
          r.cook = *t.cooked;
          r.cook.cooks = cooks;
        } else if (!t.enabled) {  // bypassed: it cost nothing
          r.cook = CookStats{0, 0, r.cook.cooks, false};
        } else {
          r.cook.cached = t.cache_hit;
        }
      }
    }
    notify_state(t.id, state);
  }

  void notify_state(NodeId id, NodeState s) {
    impl_.notify([&](GraphObserver& o) { o.evaluation_state_changed(id, s); });
  }

  // --- answer ---

  EvalResult answer(const Plug& request) const {
    EvalResult res;
    const Task& t = *tasks_[index_.at(request.node)];
    if (t.cancelled) {
      res.cancelled = true;
    } else if (!t.error.empty()) {
      res.error = t.error;
      res.failed_node = t.failed_node;
      res.cause = t.cause.empty() ? t.error : t.cause;
    } else if (!request.port.empty()) {
      const int o = t.node->output_index(request.port);
      if (o < 0) {
        res.error = blame(t, request.port) + ": no such output";
      } else if (!(res.value = t.outputs[o])) {
        res.error = blame(t, request.port) + ": not produced (the node is disabled)";
      }
      if (!res.error.empty()) res.failed_node = res.cause = t.name;
    }
    return res;
  }

  Graph::Impl& impl_;
  Cache& cache_;
  Executor& executor_;
  Counters counters_;
  const CancelToken token_;
  std::vector<std::unique_ptr<Task>> tasks_;
  std::unordered_map<NodeId, int> index_;
  std::vector<int> to_expand_;  // planned tasks whose inputs are not linked yet
  std::uint64_t generation_ = 0;
};

}  // namespace

Evaluator::Evaluator(Graph& graph, Cache& cache, Executor& executor)
    : graph_(graph), cache_(cache), executor_(executor) {}

EvalResult Evaluator::evaluate(const Plug& output, const CancelToken& parent) {
  return evaluate(std::vector<Plug>{output}, parent).front();
}

std::vector<EvalResult> Evaluator::evaluate(const std::vector<Plug>& requests,
                                            const CancelToken& parent) {
  const CancelToken token = parent.child();
  const ScopedCancelToken registered(tokens_mutex_, tokens_, token);
  Evaluation evaluation(graph_.impl(), cache_, executor_, {computed_, hits_, planned_}, token);
  return evaluation.run(requests);
}

void Evaluator::cancel() {
  std::lock_guard lock(tokens_mutex_);
  for (const CancelToken& t : tokens_) t.cancel();
}

EvalCounters Evaluator::counters() const {
  return {computed_.load(), hits_.load(), planned_.load()};
}

void Evaluator::reset_counters() {
  computed_ = 0;
  hits_ = 0;
  planned_ = 0;
}

EvalFailures failures_of(const std::vector<EvalResult>& results) {
  EvalFailures f;
  for (const EvalResult& r : results) {
    if (r.cancelled)
      f.cancelled = true;
    else if (!r.ok())
      f.causes.insert(r.cause.empty() ? r.error : r.cause);
  }
  return f;
}

}  // namespace fg::graph
