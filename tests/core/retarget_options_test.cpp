// The descriptor table of RetargetOptions: each entry reaches its own member, defaults are the
// struct's and lie in their ranges, and the one validation names the option that is out of range.
#include "core/retarget_options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

// A value of `d`'s kind other than its default (inside the range).
OptionValue other_value(const RetargetOption& d) {
  const OptionValue v = d.default_value();
  switch (d.kind) {
    case OptionKind::Bool:
      return !std::get<bool>(v);
    case OptionKind::Int:
      return std::get<int>(v) == static_cast<int>(d.range.max) ? std::get<int>(v) - 1
                                                               : std::get<int>(v) + 1;
    case OptionKind::Real:
      return (std::get<double>(v) + d.range.min) / 2 == std::get<double>(v)
                 ? (std::get<double>(v) + d.range.max) / 2
                 : (std::get<double>(v) + d.range.min) / 2;
    case OptionKind::Text:
    case OptionKind::File:
      return std::get<std::string>(v) + "_x";
    case OptionKind::Names:
      return std::vector<std::string>{"a", "b"};
    case OptionKind::Choice:
      return std::string(d.choices[d.choices[0] == std::get<std::string>(v) ? 1 : 0]);
  }
  return v;
}

TEST(RetargetOptionTable, NamesAreUniqueAndDefaultsLieInTheirRanges) {
  std::set<std::string> names;
  for (const RetargetOption& d : retarget_option_table()) {
    EXPECT_TRUE(names.insert(std::string(d.name)).second) << d.name;
    EXPECT_FALSE(d.doc.empty()) << d.name;
    const OptionValue v = d.default_value();
    if (d.kind == OptionKind::Int || d.kind == OptionKind::Real) {
      const double x = d.kind == OptionKind::Int ? std::get<int>(v) : std::get<double>(v);
      EXPECT_TRUE(std::isfinite(d.range.min) && std::isfinite(d.range.max)) << d.name;
      EXPECT_GE(x, d.range.min) << d.name;
      EXPECT_LE(x, d.range.max) << d.name;
    }
    if (d.kind == OptionKind::Choice) {
      EXPECT_GE(d.choices.size(), 2u) << d.name;
    }
  }
  EXPECT_NO_THROW(validate_retarget_options({}));
}

// Setting one entry changes that entry alone: no two entries share a member, and get reads what
// set wrote.
TEST(RetargetOptionTable, EachEntryReachesItsOwnMember) {
  const RetargetOptions defaults;
  for (const RetargetOption& d : retarget_option_table()) {
    RetargetOptions o;
    const OptionValue v = other_value(d);
    d.set(o, v);
    EXPECT_EQ(d.get(o), v) << d.name;
    for (const RetargetOption& e : retarget_option_table())
      if (e.name != d.name) {
        EXPECT_EQ(e.get(o), e.get(defaults)) << d.name << " changed " << e.name;
      }
  }
  RetargetOptions o;
  for (const RetargetOption& d : retarget_option_table()) {
    if (d.name == "shell_kb") d.set(o, 3.5);
    if (d.name == "tps_lambda") d.set(o, 0.25);
    if (d.name == "strategy") d.set(o, std::string("greedy"));
    if (d.name == "stable_markers") d.set(o, std::vector<std::string>{"nose"});
  }
  EXPECT_EQ(o.shell.kb, 3.5);
  EXPECT_EQ(o.tps.regularization, 0.25);
  EXPECT_EQ(o.strategy, SupplementalStrategy::Greedy);
  EXPECT_EQ(o.stable_markers, std::vector<std::string>{"nose"});
}

TEST(RetargetOptionTable, ValidationNamesTheOptionOutOfRange) {
  for (const RetargetOption& d : retarget_option_table()) {
    if (d.kind != OptionKind::Int && d.kind != OptionKind::Real) continue;
    RetargetOptions o;
    if (d.kind == OptionKind::Int) {
      d.set(o, static_cast<int>(d.range.min) - 1);
      EXPECT_INPUT_ERROR(validate_retarget_options(o), std::string(d.name) + " must be ≥");
      d.set(o, static_cast<int>(d.range.max) + 1);
      EXPECT_INPUT_ERROR(validate_retarget_options(o), std::string(d.name) + " must be ≤");
    } else {
      d.set(o, std::nan(""));
      EXPECT_INPUT_ERROR(validate_retarget_options(o), std::string(d.name) + " must be ≥");
      d.set(o, d.range.max * 2 + 1);
      EXPECT_INPUT_ERROR(validate_retarget_options(o), std::string(d.name) + " must be ≤");
    }
  }
}

// smoothing_hz's range holds auto (-1) and the cutoffs; the values between are refused.
TEST(RetargetOptionTable, SmoothingHzIsAutoOrACutoff) {
  RetargetOptions o;
  EXPECT_EQ(o.smoothing_hz, kAutoSmoothing);
  for (double hz : {kAutoSmoothing, 0.0, 6.0}) {
    o.smoothing_hz = hz;
    EXPECT_NO_THROW(validate_retarget_options(o));
  }
  o.smoothing_hz = -0.5;
  EXPECT_INPUT_ERROR(validate_retarget_options(o), "smoothing_hz must be -1 (auto) or >= 0");
}

TEST(RetargetOptionTable, ABadSpellingNamesTheOptionAndItsChoices) {
  for (const RetargetOption& d : retarget_option_table()) {
    if (d.kind != OptionKind::Choice) continue;
    RetargetOptions o;
    EXPECT_INPUT_ERROR(d.set(o, std::string("nonsense")), std::string(d.name), "'nonsense'",
                       std::string(d.choices[0]) + " | " + std::string(d.choices[1]));
  }
}

}  // namespace
}  // namespace fg
