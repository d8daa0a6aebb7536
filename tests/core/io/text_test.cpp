#include "core/io/text.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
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

// 16 to 19 significant digits (past Clinger's 2^53, the extended-precision path) and exponents
// around its ±27 limit, bit for bit; and decimals exactly halfway between two doubles, which that
// path hands to from_chars (2^53 + odd, scaled by powers of ten it can still hold exactly).
TEST(ParseDouble, LongSignificandsAndHalfwayCasesEqualFromChars) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::uint64_t> significand(1, 9999999999999999999ull);
  std::uniform_int_distribution<int> exponent(-32, 32), precision(16, 19);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  char buf[80];
  for (int i = 0; i < 300000; ++i) {
    switch (i % 3) {
      case 0:
        std::snprintf(buf, sizeof buf, "%llue%d", static_cast<unsigned long long>(significand(rng)),
                      exponent(rng));
        break;
      case 1:
        std::snprintf(buf, sizeof buf, "%.*g", precision(rng),
                      unit(rng) * std::pow(10.0, exponent(rng) / 2));
        break;
      default:
        std::snprintf(buf, sizeof buf, "%.*e", precision(rng) - 1,
                      unit(rng) * std::pow(10.0, exponent(rng) / 2));
    }
    expect_same_as_from_chars(buf);
  }
  for (std::uint64_t odd = 1; odd < 2000000; odd += 2 * 997) {
    const std::uint64_t halfway = (std::uint64_t{1} << 53) + odd;
    for (const char* suffix : {"", "0", "00", "e3", "e-5", "e-20"}) {
      std::snprintf(buf, sizeof buf, "%llu%s", static_cast<unsigned long long>(halfway), suffix);
      expect_same_as_from_chars(buf);
    }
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
