#include "graph/node.hpp"

namespace fg::graph {
namespace {

template <class Spec>
int index_of(const std::vector<Spec>& specs, std::string_view name) {
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (specs[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

int Node::input_index(std::string_view name) const {
  return index_of(inputs_, name);
}
int Node::output_index(std::string_view name) const {
  return index_of(outputs_, name);
}
int Node::param_index(std::string_view name) const {
  return index_of(params_, name);
}

bool Node::writes_files() const {
  for (const ParamSpec& p : params_)
    if (p.output_file) return true;
  return false;
}

PortSpec& Node::add_input(std::string name, std::string type, std::string doc) {
  return inputs_.emplace_back(PortSpec{std::move(name), std::move(type), std::move(doc), false});
}
PortSpec& Node::add_output(std::string name, std::string type, std::string doc) {
  return outputs_.emplace_back(PortSpec{std::move(name), std::move(type), std::move(doc), false});
}
ParamSpec& Node::add_param(ParamSpec spec) {
  return params_.emplace_back(std::move(spec));
}

void Node::set_pass_through(std::string_view input, std::string_view output) {
  const int in = input_index(input), out = output_index(output);
  if (in < 0 || out < 0)
    throw RegistryError("pass-through " + std::string(input) + " -> " + std::string(output) +
                        ": no such input or output");
  pass_through_ = std::pair{in, out};
}

bool ComputeContext::has_input(std::string_view port) const {
  const int i = b_.node->input_index(port);
  return i >= 0 && (*b_.inputs)[i] != nullptr;
}

const ValuePtr& ComputeContext::input(std::string_view port) const {
  const int i = b_.node->input_index(port);
  if (i < 0) throw PortError(std::string(port), "no such input");
  const ValuePtr& v = (*b_.inputs)[i];
  if (!v) throw PortError(std::string(port), "input is not connected");
  return v;
}

const ParamValue& ComputeContext::param(std::string_view name) const {
  const int i = b_.node->param_index(name);
  if (i < 0) throw PortError(std::string(name), "no such parameter");
  return (*b_.params)[i];
}

const std::string& ComputeContext::output_dir() const {
  static const std::string none;
  return b_.output_dir ? *b_.output_dir : none;
}

void ComputeContext::set_output(std::string_view port, ValuePtr value) {
  const int i = b_.node->output_index(port);
  if (i < 0) throw PortError(std::string(port), "no such output");
  if (!value) throw PortError(std::string(port), "output set to null");
  (*b_.outputs)[i] = std::move(value);
}

}  // namespace fg::graph
