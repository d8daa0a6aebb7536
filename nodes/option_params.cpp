#include "nodes/option_params.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace fg::nodes {
namespace {

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::string current;
  for (char c : text + ",") {
    if (c == ',') {
      if (!current.empty()) names.push_back(current);
      current.clear();
    } else if (c != ' ') {
      current += c;
    }
  }
  return names;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ",") + name;
  return text;
}

}  // namespace

graph::ParamValue to_param_value(const OptionValue& value) {
  if (const auto* names = std::get_if<std::vector<std::string>>(&value)) return join_names(*names);
  if (const auto* i = std::get_if<int>(&value)) return std::int64_t{*i};
  if (const auto* x = std::get_if<double>(&value)) return *x;
  if (const auto* b = std::get_if<bool>(&value)) return *b;
  return std::get<std::string>(value);
}

OptionValue to_option_value(const graph::ParamValue& value, OptionKind kind) {
  switch (kind) {
    case OptionKind::Bool:
      return std::get<bool>(value);
    case OptionKind::Int:
      return static_cast<int>(std::get<std::int64_t>(value));
    case OptionKind::Real:
      return std::get<double>(value);
    case OptionKind::Text:
    case OptionKind::File:
    case OptionKind::Choice:
      return std::get<std::string>(value);
    case OptionKind::Names:
      return split_names(std::get<std::string>(value));
  }
  return {};
}

graph::ParamSpec option_param_spec(std::string_view name, OptionKind kind, const OptionValue& value,
                                   const OptionRange& range,
                                   std::span<const std::string_view> choices,
                                   std::string_view doc) {
  const std::string n(name);
  graph::ParamSpec spec;
  switch (kind) {
    case OptionKind::Bool:
      spec = graph::ParamSpec::boolean(n, std::get<bool>(value));
      break;
    case OptionKind::Int:
      spec = graph::ParamSpec::integer(n, std::get<int>(value));
      break;
    case OptionKind::Real:
      spec = graph::ParamSpec::real(n, std::get<double>(value));
      break;
    case OptionKind::Text:
    case OptionKind::Names:
      spec = graph::ParamSpec::text(n, std::get<std::string>(to_param_value(value)));
      break;
    case OptionKind::File:  // an input file: resolved against the preset's folder, tracked
      spec = graph::ParamSpec::path(n, std::get<std::string>(value)).hint("file:*").track_file();
      break;
    case OptionKind::Choice:
      spec = graph::ParamSpec::choice(n, std::vector<std::string>(choices.begin(), choices.end()),
                                      std::get<std::string>(value));
      break;
  }
  if (kind == OptionKind::Int || kind == OptionKind::Real) {
    if (std::isfinite(range.min)) spec.min = range.min;
    if (std::isfinite(range.max)) spec.max = range.max;
  }
  spec.describe(std::string(doc));
  return spec;
}

void hash_option_value(graph::Hasher& h, const OptionValue& value) {
  h.u64(value.index());
  std::visit(
      [&h](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>)
          h.boolean(v);
        else if constexpr (std::is_same_v<T, int>)
          h.i64(v);
        else if constexpr (std::is_same_v<T, double>)
          h.f64(v);
        else if constexpr (std::is_same_v<T, std::string>)
          h.string(v);
        else {
          h.u64(v.size());
          for (const std::string& s : v) h.string(s);
        }
      },
      value);
}

}  // namespace fg::nodes
