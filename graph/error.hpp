// Errors raised by graph/: each message names the node, port, parameter, type or file involved.
#pragma once

#include <stdexcept>
#include <string>

namespace fg::graph {

// A refused edit: unknown node or port, incompatible types, occupied input, cycle, bad value.
class EditError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A node type or port type that cannot be registered (duplicate name, invalid declaration).
class RegistryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A preset that cannot be read: malformed JSON (message has file:line:column), unknown type,
// newer type version, unknown parameter, bad wire.
class PresetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown from compute() to blame one port, e.g. PortError("mesh", "has no faces").
class PortError : public std::runtime_error {
 public:
  PortError(std::string port, const std::string& message)
      : std::runtime_error(message), port_(std::move(port)) {}
  const std::string& port() const { return port_; }

 private:
  std::string port_;
};

// Thrown by ComputeContext::check_cancelled(); the evaluator treats it as "stopped", not failed.
class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "evaluation cancelled"; }
};

}  // namespace fg::graph
