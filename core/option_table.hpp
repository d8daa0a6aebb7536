// Descriptor tables for options structs: each option is declared once, as {name, member, range,
// doc}, and its default is read from a default-constructed struct. A table drives everything that
// names its options: a node's parameters and their reading in compute, cache hashing, a report's
// options, command-line flags (--name-with-dashes) and the validation (validate_options).
//
//   option<&Options::member>("name", group, {lo, hi}, "doc")
//   option<&Options::nested, &Nested::member>("name", group, {lo, hi}, "doc")  // a member's member
//
// Member types: bool, int, double, std::string, OptionFile (a file's path),
// std::vector<std::string> (a list of names) and enums for which option_spellings(Enum) is found by
// argument-dependent lookup (the spelling of value i at index i). The range applies to int and
// double members; `group` is the table's own tag (e.g. the pipeline stage that reads the option).
// core/retarget_options.hpp is an example.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace fg {

enum class OptionKind { Bool, Int, Real, Text, File, Names, Choice };

// A file an option names, as text; the tools read it (core reads no files) and treat it as an
// input file: a node parameter of kind Path, resolved against the preset's folder and tracked.
struct OptionFile {
  std::string path;  // "" for none
  bool operator==(const OptionFile&) const = default;
};

// An option's value as the tools see it: a Choice by its spelling, Names as a list.
using OptionValue = std::variant<bool, int, double, std::string, std::vector<std::string>>;

struct OptionRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

// The index of `text` in `spellings`; otherwise InputError
// "<parameter>: '<text>' is not a <noun> (a | b | c)".
int parse_spelling(std::span<const std::string_view> spellings, std::string_view text,
                   std::string_view parameter, std::string_view noun);

// InputError "<name> must be ≥ <min>" (also for NaN) or "<name> must be ≤ <max>".
void check_option_range(std::string_view name, const OptionRange& range, double value);

template <class Options, class Group>
struct OptionDescriptor {
  std::string_view name;
  Group group;
  OptionKind kind;
  OptionRange range;                          // Int and Real
  std::span<const std::string_view> choices;  // Choice: the spellings, index = enum value
  std::string_view doc;
  // The member itself; a Choice as its int enum value (get/set translate spellings).
  OptionValue (*read)(const Options&);
  void (*write)(Options&, const OptionValue&);

  OptionValue get(const Options& o) const {
    OptionValue v = read(o);
    if (kind == OptionKind::Choice)
      return std::string(choices[static_cast<std::size_t>(std::get<int>(v))]);
    return v;
  }
  // `value` holds the kind's type (a Choice its spelling: InputError naming the option if it has
  // no such spelling).
  void set(Options& o, const OptionValue& value) const {
    if (kind != OptionKind::Choice) return write(o, value);
    write(o, parse_spelling(choices, std::get<std::string>(value), name, "choice"));
  }
  OptionValue default_value() const { return get(Options{}); }
};

// Throws InputError naming the first option of `table` whose value in `o` is outside its range.
template <class Options, class Group>
void validate_options(std::span<const OptionDescriptor<Options, Group>> table, const Options& o) {
  for (const OptionDescriptor<Options, Group>& d : table) {
    if (d.kind == OptionKind::Int) check_option_range(d.name, d.range, std::get<int>(d.read(o)));
    if (d.kind == OptionKind::Real)
      check_option_range(d.name, d.range, std::get<double>(d.read(o)));
  }
}

namespace option_detail {

template <class Member>
struct MemberOf;
template <class Class, class T>
struct MemberOf<T Class::*> {
  using type = Class;
};

// The member reached by following member pointers First, Rest... from an Options object.
template <auto First, auto... Rest>
struct MemberPath {
  using Options = typename MemberOf<decltype(First)>::type;
  template <class O>
  static auto& of(O& o) {
    if constexpr (sizeof...(Rest) == 0)
      return o.*First;
    else
      return MemberPath<Rest...>::of(o.*First);
  }
  using Value = std::remove_cvref_t<decltype(of(std::declval<Options&>()))>;
};

template <class T>
constexpr OptionKind kind_of() {
  if constexpr (std::is_same_v<T, bool>)
    return OptionKind::Bool;
  else if constexpr (std::is_same_v<T, int>)
    return OptionKind::Int;
  else if constexpr (std::is_same_v<T, double>)
    return OptionKind::Real;
  else if constexpr (std::is_same_v<T, std::string>)
    return OptionKind::Text;
  else if constexpr (std::is_same_v<T, OptionFile>)
    return OptionKind::File;
  else if constexpr (std::is_same_v<T, std::vector<std::string>>)
    return OptionKind::Names;
  else {
    static_assert(std::is_enum_v<T>,
                  "an option is bool, int, double, text, a file, names or an enum");
    return OptionKind::Choice;
  }
}

}  // namespace option_detail

// One table entry: the option `name` at the member reached by Path (see the top of this file).
template <auto... Path, class Group>
auto option(std::string_view name, Group group, OptionRange range, std::string_view doc) {
  using P = option_detail::MemberPath<Path...>;
  using Options = typename P::Options;
  using T = typename P::Value;
  std::span<const std::string_view> choices;
  if constexpr (std::is_enum_v<T>) choices = option_spellings(T{});
  return OptionDescriptor<Options, Group>{name,
                                          group,
                                          option_detail::kind_of<T>(),
                                          range,
                                          choices,
                                          doc,
                                          [](const Options& o) -> OptionValue {
                                            if constexpr (std::is_enum_v<T>)
                                              return static_cast<int>(P::of(o));
                                            else if constexpr (std::is_same_v<T, OptionFile>)
                                              return P::of(o).path;
                                            else
                                              return P::of(o);
                                          },
                                          [](Options& o, const OptionValue& v) {
                                            if constexpr (std::is_enum_v<T>)
                                              P::of(o) = static_cast<T>(std::get<int>(v));
                                            else if constexpr (std::is_same_v<T, OptionFile>)
                                              P::of(o).path = std::get<std::string>(v);
                                            else
                                              P::of(o) = std::get<T>(v);
                                          }};
}

}  // namespace fg
