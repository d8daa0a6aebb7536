#include "core/io/text.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

namespace {

// What parse_double must equal: from_chars over the whole token (after an optional '+').
bool reference(const std::string& token, double& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && end == last && !token.empty();
}

void expect_same_as_from_chars(const std::string& token) {
  double mine = 0, theirs = 0;
  const bool ok = fg::parse_double(token, mine);
  ASSERT_EQ(ok, reference(token, theirs)) << "'" << token << "'";
  if (ok) {
    EXPECT_EQ(std::memcmp(&mine, &theirs, sizeof mine), 0)
        << "'" << token << "': " << mine << " vs " << theirs;
  }
}

// The fast path must be invisible: the same bits as from_chars on every spelling writers use.
TEST(ParseDouble, EqualsFromCharsBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> scale(-30, 30), precision(1, 17);
  char buf[64];
  for (int i = 0; i < 200000; ++i) {
    const double x = unit(rng) * std::pow(10.0, scale(rng));
    const int p = precision(rng);
    switch (i % 4) {
      case 0:
        std::snprintf(buf, sizeof buf, "%.*g", p, x);
        break;
      case 1:
        std::snprintf(buf, sizeof buf, "%.*f", p % 10, x);
        break;
      case 2:
        std::snprintf(buf, sizeof buf, "%.*e", p, x);
        break;
      default: {
        const auto [end, ec] = std::to_chars(buf, buf + sizeof buf - 1, x);
        (void)ec;
        *end = '\0';
      }
    }
    expect_same_as_from_chars(buf);
  }
}

TEST(ParseDouble, EdgeSpellings) {
  for (const char* token : {"0",
                            "-0",
                            "-0.0",
                            "+1.5",
                            "1.",
                            ".5",
                            "-.5",
                            "1e22",
                            "1e23",
                            "1e-22",
                            "1e-23",
                            "9007199254740992",
                            "9007199254740993",
                            "123456789012345678901234567890",
                            "0.1",
                            "1.0000000000000000000001",
                            "4.9406564584124654e-324",
                            "1e-400",
                            "1e400",
                            "inf",
                            "-inf",
                            "nan",
                            "",
                            "-",
                            "+",
                            ".",
                            "1e",
                            "1e+",
                            "e5",
                            "1.5x",
                            "0x1p3",
                            "1,5",
                            " 1",
                            "1 ",
                            "00012.5000",
                            "1E5",
                            "1e+05",
                            "-1e-05",
                            "1e0000000000000000000001"})
    expect_same_as_from_chars(token);
}

}  // namespace
