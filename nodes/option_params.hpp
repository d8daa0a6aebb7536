// Options structs as node parameters, from their descriptor tables (core/option_table.hpp): an
// option's ParamSpec (default, range, choices and doc from the table and the struct), the
// conversions between option and parameter values, and an options struct's content hash.
#pragma once

#include <cmath>
#include <span>

#include "core/option_table.hpp"
#include "graph/hash.hpp"
#include "graph/param.hpp"

namespace fg::nodes {

// Names (a list) travel as one comma-separated text parameter; spaces around names are dropped.
graph::ParamValue to_param_value(const OptionValue& value);
// `value` as an option of `kind`; an integer parameter narrows to int.
OptionValue to_option_value(const graph::ParamValue& value, OptionKind kind);
// The kind's parameter kind and a spec with default `value`, range (where finite) and `choices`.
graph::ParamSpec option_param_spec(std::string_view name, OptionKind kind, const OptionValue& value,
                                   const OptionRange& range,
                                   std::span<const std::string_view> choices, std::string_view doc);
void hash_option_value(graph::Hasher& h, const OptionValue& value);

template <class Options, class Group>
graph::ParamSpec option_param_spec(const OptionDescriptor<Options, Group>& d) {
  return option_param_spec(d.name, d.kind, d.default_value(), d.range, d.choices, d.doc);
}

// Every option of `table`, by name and value, into `h`.
template <class Options, class Group>
void hash_options(graph::Hasher& h, std::span<const OptionDescriptor<Options, Group>> table,
                  const Options& o) {
  h.u64(table.size());
  for (const OptionDescriptor<Options, Group>& d : table) {
    h.string(d.name);
    hash_option_value(h, d.get(o));
  }
}

}  // namespace fg::nodes
