// Internal: the graph's records, shared by graph.cpp and evaluator.cpp. Not a public header.
#pragma once

#include <functional>
#include <mutex>
#include <unordered_map>

#include "graph/graph.hpp"

namespace fg::graph {

struct SourceRef {
  NodeId node = kNoNode;
  int output = 0;
};

struct ConsumerRef {
  NodeId node = kNoNode;
  int input = 0;
  int output = 0;  // which of our outputs feeds it
};

struct NodeRecord {
  NodeId id = kNoNode;
  std::string name;
  std::shared_ptr<const Node> node;
  std::vector<ParamValue> params;  // declaration order
  bool enabled = true;
  ValuePtr external;
  std::vector<std::optional<SourceRef>> inputs;  // declaration order
  std::vector<ConsumerRef> consumers;
  std::optional<std::array<double, 2>> position;

  // Evaluation memo. Invariant: a clean node has only clean nodes upstream, so dirtying can
  // stop at a node that is already dirty.
  bool clean = false;
  std::vector<Hash128> output_keys;  // cache keys of the outputs last produced
  std::string error;                 // last failure ("Node.port: message"), if any
  std::string failed_node;           // the node where that failure started
  std::string cause;                 // that node's own message
  NodeState state = NodeState::Dirty;
  CookStats cook;  // the last compute()'s cost (evaluator.cpp records it)
};

struct Graph::Impl {
  mutable std::mutex mutex;
  std::unordered_map<NodeId, NodeRecord> records;  // references stay valid across inserts
  std::vector<NodeId> order;
  std::unordered_map<std::string, NodeId> by_name;
  std::vector<ExposedParam> exposed;
  std::string base_dir;
  std::string output_dir;
  std::map<std::string, std::string> ui_settings;
  NodeId next_id = 1;
  // Bumped by every edit that can change a value; an evaluation that started under another
  // generation computes and caches, but marks nothing clean.
  std::uint64_t generation = 0;
  std::vector<CancelToken> running;  // tokens of evaluations in progress

  std::mutex observers_mutex;
  std::vector<GraphObserver*> observers;

  NodeRecord& record(NodeId id);  // EditError if unknown; mutex held
  const NodeRecord& record(NodeId id) const;
  void notify(const std::function<void(GraphObserver&)>& call);
};

}  // namespace fg::graph
