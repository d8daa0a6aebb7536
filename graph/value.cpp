#include "graph/value.hpp"

namespace fg::graph {

Hash128 Value::hash() const {
  std::call_once(hash_once_, [this] { hash_ = compute_hash(); });
  return hash_;
}

}  // namespace fg::graph
