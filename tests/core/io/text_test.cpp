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

// 16 to 19 significant digits (past 2^53) and exponents around the fast path's limits, bit for
// bit; and decimals exactly halfway between two doubles (2^53 + odd, scaled by powers of ten),
// which must round to even.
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

// Every significand length from 1 to 20 digits, both signs, spelled with the point anywhere and
// decimal exponents across the fast path's range [-27, 55] and past it, and the extremes of the
// doubles (denormals, the largest, overflow and underflow): bit for bit.
TEST(ParseDouble, EverySignificandLengthAndExponentEqualsFromChars) {
  std::mt19937_64 rng(13);
  std::uniform_int_distribution<int> exponent(-40, 70);
  std::string token;
  for (int i = 0; i < 400000; ++i) {
    const int digits = 1 + i % 20;
    token.clear();
    if (rng() & 1) token += '-';
    for (int k = 0; k < digits; ++k) token += static_cast<char>('0' + rng() % 10);
    const int point = static_cast<int>(rng() % static_cast<std::uint64_t>(digits + 2)) - 1;
    if (point >= 0) token.insert(token.size() - static_cast<size_t>(point), ".");
    if (i % 3 != 0) token += (rng() & 1 ? "e" : "E") + std::to_string(exponent(rng));
    expect_same_as_from_chars(token);
  }
  for (const char* token :
       {"4.9406564584124654e-324", "2.2250738585072009e-308", "2.2250738585072014e-308",
        "1.7976931348623157e308", "1.7976931348623159e308", "-1e-320", "9999999999999999999e55",
        "9999999999999999999e-27", "1e-27", "1e55", "1e56", "1e-28", "18446744073709551615",
        "18446744073709551616", "0.000000000000000000000000000001", "-0e10", "0e-400"})
    expect_same_as_from_chars(token);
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
