#include "graph/builtin_nodes.hpp"

#include "graph/error.hpp"
#include "graph/evaluator.hpp"
#include "graph/registry.hpp"

namespace fg::graph {
namespace {

ParamSpec type_param() {
  return ParamSpec::text("type", std::string(kAnyType))
      .describe("port type this value must have (Any accepts every type)");
}

void check_type(const ComputeContext& ctx, const ValuePtr& value, const char* port) {
  const auto& expected = ctx.param_as<std::string>("type");
  if (expected != kAnyType && value->type() != expected)
    throw PortError(port, "expected " + expected + ", got " + std::string(value->type()));
}

}  // namespace

InputNode::InputNode() {
  add_output("value", std::string(kAnyType), "the value set from code");
  add_param(type_param());
}

void InputNode::compute(ComputeContext& ctx) const {
  const ValuePtr& value = ctx.external_value();
  if (!value) throw PortError("value", "no value was set on this input");
  check_type(ctx, value, "value");
  ctx.set_output("value", value);
}

OutputNode::OutputNode() {
  add_input("value", std::string(kAnyType), "the result to publish");
  add_output("value", std::string(kAnyType));
  add_param(type_param());
  set_pass_through("value", "value");
}

void OutputNode::compute(ComputeContext& ctx) const {
  const ValuePtr& value = ctx.input("value");
  check_type(ctx, value, "value");
  ctx.set_output("value", value);
}

GroupNode::GroupNode(std::unique_ptr<Graph> inner) : inner_(std::move(inner)) {
  for (NodeId id : inner_->nodes()) {
    const std::string type = inner_->type(id);
    const std::string port_type = type == kInputType || type == kOutputType
                                      ? std::get<std::string>(inner_->param(id, "type"))
                                      : std::string();
    if (type == kInputType) {
      add_input(inner_->name(id), port_type);
      input_nodes_.push_back(id);
    } else if (type == kOutputType) {
      add_output(inner_->name(id), port_type);
      output_plugs_.push_back(Plug{id, "value"});
    }
  }
  for (const ExposedParam& e : inner_->exposed()) {
    ParamSpec spec = inner_->exposed_spec(e.name);
    spec.name = e.name;
    spec.default_value = inner_->exposed_value(e.name);
    add_param(std::move(spec));
  }
  structure_ = inner_->structure_hash();
  for (NodeId id : inner_->nodes())
    writes_files_ = writes_files_ || inner_->node(id)->writes_files();
}

void GroupNode::compute(ComputeContext& ctx) const {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < input_nodes_.size(); ++i) {
    const std::string& port = inputs()[i].name;
    inner_->set_external_value(input_nodes_[i], ctx.has_input(port) ? ctx.input(port) : nullptr);
  }
  for (const ParamSpec& p : params()) inner_->set_exposed(p.name, ctx.param(p.name));
  inner_->set_output_dir(ctx.output_dir());
  Evaluator evaluator(*inner_, ctx.cache(), ctx.executor());
  const auto results = evaluator.evaluate(output_plugs_, ctx.cancel_token());
  for (std::size_t o = 0; o < results.size(); ++o) {
    if (results[o].cancelled) throw Cancelled();
    if (!results[o].ok())
      throw PortError(
          outputs()[o].name,
          "inside the group: " + results[o].error +
              (results[o].cause != results[o].error ? " (" + results[o].cause + ")" : ""));
    ctx.set_output(outputs()[o].name, results[o].value);
  }
}

void edit_group(Graph& outer, NodeId id, const std::function<void(Graph& inner)>& change) {
  const std::shared_ptr<const Node> node = outer.node(id);
  if (const auto* ref = dynamic_cast<const ReferenceNode*>(node.get()))
    throw EditError("'" + outer.name(id) + "' is a Reference to '" + ref->path() +
                    "': its graph is the preset file's and cannot be edited here");
  const auto* group = dynamic_cast<const GroupNode*>(node.get());
  if (!group)
    throw EditError("'" + outer.name(id) + "' (" + node->type_info().name + ") is not a Group");
  std::unique_ptr<Graph> copy = group->inner().clone();
  for (const ParamSpec& p : group->params()) copy->set_exposed(p.name, outer.param(id, p.name));
  change(*copy);
  auto edited = std::make_unique<GroupNode>(std::move(copy));
  outer.registry().adopt(*edited, kGroupType);
  outer.replace_node(id, std::move(edited));
}

void register_builtin_nodes(Registry& registry) {
  registry.register_node<InputNode>(
      {kInputType, "Graph", 1, "A value fed into the graph from code (Python, Blender)."});
  registry.register_node<OutputNode>({kOutputType, "Graph", 1, "A named result of the graph."});
  registry.register_node({kGroupType, "Graph", 1, "A graph inside a node."}, [&registry] {
    return std::make_unique<GroupNode>(std::make_unique<Graph>(registry));
  });
  registry.register_node(
      {kReferenceType, "Graph", 1, "A preset file used as one node."}, [&registry] {
        return std::make_unique<ReferenceNode>(std::make_unique<Graph>(registry), "");
      });
}

}  // namespace fg::graph
