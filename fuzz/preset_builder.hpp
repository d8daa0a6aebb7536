// The structure-aware preset fuzzer's generator: the input bytes are a stream of choices that
// build well-formed-looking presets, so that the fuzzer spends its time in the loader's logic
// (node types, parameters of every kind and wrong kinds, wires between real ports, exposed
// parameters, Groups nested deep, References fanning out, chaining, cycling, pointing at missing
// files, folders and paths outside the preset's folder) instead of in JSON syntax errors. Each
// input writes a main preset and up to 4 referenced files into one scratch folder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fg::fuzz {

// Reads choices from the fuzz input; once it is used up every choice is 0.
class Choices {
 public:
  Choices(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  unsigned byte() { return at_ < size_ ? data_[at_++] : 0; }
  unsigned below(unsigned n) { return n == 0 ? 0 : byte() % n; }
  bool coin() { return byte() & 1; }
  bool empty() const { return at_ >= size_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

// What the generator knows of the node types: names, their ports and parameters.
struct NodeShape {
  std::string type;
  std::vector<std::string> inputs, outputs, params;
};

class PresetBuilder {
 public:
  PresetBuilder(Choices& c, std::vector<NodeShape> shapes) : c_(c), shapes_(std::move(shapes)) {}

  // file name -> text: "main.json" and the files its References name.
  std::map<std::string, std::string> build() {
    std::map<std::string, std::string> files;
    const unsigned extra = c_.below(5);
    for (unsigned i = 0; i < extra; ++i) files["ref" + std::to_string(i) + ".json"] = graph(0, 3);
    files["main.json"] = graph(0, 6);
    return files;
  }

 private:
  std::string quoted(const std::string& s) { return "\"" + s + "\""; }

  std::string text_value() {
    static const char* const texts[] = {"",          "m.obj",     "../m.obj", "/etc/passwd",
                                        "sub/x",     "1-5",       "gltf",     "json",
                                        "\xff\xfe",  "a\nb",      "markers",  "/dev/zero",
                                        "ref0.json", "main.json", "..",       "out.glb"};
    return quoted(texts[c_.below(16)]);
  }

  std::string nested(unsigned depth) {
    if (depth == 0) return "1";
    const char open = c_.coin() ? '[' : '{';
    std::string inner = nested(depth - 1);
    return open == '[' ? "[" + inner + "]" : "{\"k\": " + inner + "}";
  }

  std::string value() {
    switch (c_.below(9)) {
      case 0:
        return c_.coin() ? "true" : "false";
      case 1:
        return std::to_string(static_cast<int>(c_.byte()) - 128);
      case 2:
        return c_.coin() ? "1e308" : "-0.5";
      case 3:
        return "[1, 2, 3]";
      case 4:
        return "[\"x\"]";
      case 5:
        return "null";
      case 6:
        return nested(c_.below(40) * (c_.coin() ? 1 : 10));
      default:
        return text_value();
    }
  }

  std::string reference_target() {
    static const char* const targets[] = {
        "ref0.json",    "ref1.json",    "ref2.json",     "ref3.json", "main.json",
        "missing.json", "../ref0.json", "/etc/hostname", ".",         "sub"};
    return targets[c_.below(10)];
  }

  std::string graph(unsigned depth, unsigned max_nodes) {
    std::vector<std::pair<std::string, const NodeShape*>> nodes;  // name, shape (null: special)
    std::string out =
        "{ \"format_version\": " + std::string(c_.below(8) ? "1" : "2") + ",\n  \"nodes\": [";
    const unsigned count = c_.below(max_nodes + 1);
    for (unsigned i = 0; i < count; ++i) {
      const std::string name = c_.below(8) ? "N" + std::to_string(i) : "N0";  // sometimes twice
      std::string node = "{ \"name\": " + quoted(name) +
                         ", \"type_version\": " + std::to_string(c_.below(6) ? 1 : 9);
      const unsigned kind = c_.below(10);
      if (kind == 0 && depth < 8) {
        node += ", \"type\": \"Group\", \"graph\": " + graph(depth + 1, 3);
        nodes.push_back({name, nullptr});
      } else if (kind == 1) {
        node += ", \"type\": \"Reference\", \"reference\": " + quoted(reference_target());
        nodes.push_back({name, nullptr});
      } else if (!shapes_.empty()) {
        const NodeShape& shape = shapes_[c_.below(static_cast<unsigned>(shapes_.size()))];
        node += ", \"type\": " + quoted(shape.type);
        if (c_.coin()) {
          node += ", \"params\": {";
          const unsigned params = c_.below(4);
          for (unsigned p = 0; p < params; ++p) {
            const std::string param =
                shape.params.empty() || c_.below(8) == 0
                    ? "nope"
                    : shape.params[c_.below(static_cast<unsigned>(shape.params.size()))];
            node += (p ? ", " : " ") + quoted(param) + ": " + value();
          }
          node += " }";
        }
        if (c_.below(8) == 0) node += ", \"enabled\": " + value();
        nodes.push_back({name, &shape});
      }
      node += " }";
      out += (i ? ",\n    " : "\n    ") + node;
    }
    out += " ],\n  \"wires\": [";
    const unsigned wires = nodes.empty() ? 0 : c_.below(5);
    for (unsigned w = 0; w < wires; ++w) {
      const auto& from = nodes[c_.below(static_cast<unsigned>(nodes.size()))];
      const auto& to = nodes[c_.below(static_cast<unsigned>(nodes.size()))];
      const std::string out_port =
          from.second && !from.second->outputs.empty()
              ? from.second->outputs[c_.below(static_cast<unsigned>(from.second->outputs.size()))]
              : "out";
      const std::string in_port =
          to.second && !to.second->inputs.empty()
              ? to.second->inputs[c_.below(static_cast<unsigned>(to.second->inputs.size()))]
              : "in";
      out += std::string(w ? ", " : " ") + "{ \"from\": " + quoted(from.first + "." + out_port) +
             ", \"to\": " + quoted(to.first + "." + in_port) + " }";
    }
    out += " ]";
    if (!nodes.empty() && c_.coin()) {
      const auto& n = nodes[c_.below(static_cast<unsigned>(nodes.size()))];
      const std::string param =
          n.second && !n.second->params.empty()
              ? n.second->params[c_.below(static_cast<unsigned>(n.second->params.size()))]
              : "path";
      out += ",\n  \"exposed\": { " + quoted(c_.coin() ? "x" : "path") + ": " +
             quoted(n.first + "." + param) + " }";
    }
    if (c_.below(4) == 0) out += ",\n  \"ui\": { \"positions\": { \"N0\": [" + value() + ", 1] } }";
    return out + " }";
  }

  Choices& c_;
  std::vector<NodeShape> shapes_;
};

}  // namespace fg::fuzz
