#include "core/io/fast_decimal.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>

namespace fg {
namespace {

// A decimal [-]digits[.digits][e[±]digits] with at most 19 significant digits, read as the
// integer m of those digits and the power of ten k it is scaled by.
struct Decimal {
  std::uint64_t m = 0;
  int exponent = 0;
  bool negative = false;
};

// Returns the decimal's end, or null when it is not one (too many digits, no digits, an exponent
// past ±10000, 10000 digits or more with zeros): from_chars decides then.
const char* scan_decimal(const char* p, const char* last, Decimal& d) {
  d.negative = p < last && *p == '-';
  if (d.negative) ++p;
  const char* const digits_start = p;
  while (p < last && *p == '0') ++p;  // leading zeros are not significant
  const char* const integer_start = p;
  // Integer parts are short in mesh files (a digit or two): one at a time is quicker there.
  for (; p < last && static_cast<unsigned>(*p - '0') < 10u && p - integer_start < 8; ++p)
    d.m = 10 * d.m + static_cast<unsigned>(*p - '0');
  if (p - integer_start == 8) p = take_digits(p, last, d.m);
  std::ptrdiff_t significant = p - integer_start, digits = p - digits_start;
  if (p < last && *p == '.') {
    const char* const fraction_start = ++p;
    if (significant == 0)
      while (p < last && *p == '0') ++p;  // zeros after the point, before any significant digit
    const char* const significant_start = p;
    p = take_digits(p, last, d.m);
    significant += p - significant_start;
    digits += p - fraction_start;
    if (digits > 10000) return nullptr;  // and from_chars reads it; the exponent stays an int
    d.exponent = -static_cast<int>(p - fraction_start);
  }
  if (digits == 0 || significant > 19 || digits > 10000) return nullptr;
  auto digit = [](char c) { return static_cast<unsigned>(c - '0') < 10u; };
  if (p < last && (*p == 'e' || *p == 'E')) {
    ++p;
    const bool minus = p < last && *p == '-';
    if (p < last && (*p == '-' || *p == '+')) ++p;
    int e = 0, e_digits = 0;
    for (; p < last && digit(*p); ++p, ++e_digits) {
      if (e > 10000) return nullptr;
      e = 10 * e + (*p - '0');
    }
    if (e_digits == 0) return nullptr;  // "1e" or "1e+": from_chars reads the 1 alone
    d.exponent += minus ? -e : e;
  }
  if (p < last && (*p == '.' || *p == 'e' || *p == 'E' || digit(*p))) return nullptr;
  return p;
}

// Clinger's fast path: m ≤ 2^53 and |q| ≤ 22 make m and 10^|q| exact doubles, so one IEEE
// multiplication or division is the correctly rounded value (the short numbers of most files).
bool clinger(std::uint64_t m, int q, bool negative, double& value) {
  static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (m > (std::uint64_t{1} << 53) || q < -22 || q > 22) return false;
  const auto x = static_cast<double>(m);
  const double magnitude = q >= 0 ? x * kPowers[q] : x / kPowers[-q];
  value = negative ? -magnitude : magnitude;
  return true;
}

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 Uint128;

// 5^q for q in [kMinPower, kMaxPower] to 128 bits, its top bit set: exact for q ≥ 0 (5^55 <
// 2^128); for q < 0 the reciprocal ⌊2^b / 5^-q⌋ + 1 with b = 127 + ⌈log2 5^-q⌉ (5^27 < 2^64).
// In this range the product with a 64-bit significand always decides the rounding (fast_float's
// "safe exponents"); outside it from_chars reads the number.
constexpr int kMinPower = -27;
constexpr int kMaxPower = 55;
struct Power {
  std::uint64_t high, low;
};

constexpr Power power_of_five(int q) {
  Uint128 p = 1;
  for (int i = 0; i < (q < 0 ? -q : q); ++i) p *= 5;
  if (q >= 0) {
    while (!(p >> 127)) p <<= 1;
    return {static_cast<std::uint64_t>(p >> 64), static_cast<std::uint64_t>(p)};
  }
  const auto divisor = static_cast<std::uint64_t>(p);  // < 2^64
  int z = 0;
  while ((Uint128{1} << z) < p) ++z;
  // ⌊2^(127 + z) / divisor⌋, 2^(127 + z) < 2^191 taken as three 64-bit words, top first.
  const int b = 127 + z;
  std::uint64_t words[3] = {0, 0, 0};  // most significant first
  words[2 - b / 64] = std::uint64_t{1} << (b % 64);
  Uint128 remainder = 0, quotient = 0;
  for (const std::uint64_t word : words) {
    const Uint128 current = (remainder << 64) | word;
    quotient = (quotient << 64) | (current / divisor);  // the top word's quotient is 0
    remainder = current % divisor;
  }
  quotient += 1;
  return {static_cast<std::uint64_t>(quotient >> 64), static_cast<std::uint64_t>(quotient)};
}

constexpr std::array<Power, kMaxPower - kMinPower + 1> kPowersOfFive = [] {
  std::array<Power, kMaxPower - kMinPower + 1> table{};
  for (int q = kMinPower; q <= kMaxPower; ++q)
    table[static_cast<size_t>(q - kMinPower)] = power_of_five(q);
  return table;
}();

// m·10^q (m ≠ 0) correctly rounded, or false when the product leaves it open: the top 64 bits
// of m·5^q (and the next 64 where the first 55 bits end in ones that a carry could flip) hold
// the 53-bit significand, a rounding bit and whether anything is below it.
bool eisel_lemire(std::uint64_t m, int q, bool negative, double& value) {
  if (q < kMinPower || q > kMaxPower) return false;
  const Power& power = kPowersOfFive[static_cast<size_t>(q - kMinPower)];
  const int leading_zeros = std::countl_zero(m);
  const std::uint64_t w = m << leading_zeros;
  Uint128 product = Uint128{w} * power.high;
  auto high = static_cast<std::uint64_t>(product >> 64), low = static_cast<std::uint64_t>(product);
  if ((high & 0x1FF) == 0x1FF) {  // 64 - 55 bits below the significand and rounding bit
    const auto carry = static_cast<std::uint64_t>((Uint128{w} * power.low) >> 64);
    low += carry;
    if (low < carry) ++high;
  }
  if (low == ~std::uint64_t{0}) return false;  // never in this range, checked all the same
  const int upper_bit = static_cast<int>(high >> 63);
  const int shift = upper_bit + 64 - 52 - 3;
  std::uint64_t mantissa = high >> shift;
  // ⌊q·log2(10)⌋ + 63 by fixed point, then the binary exponent's bias.
  int exponent = (((152170 + 65536) * q) >> 16) + 63 + upper_bit - leading_zeros + 1023;
  if (exponent <= 0 || exponent >= 0x7FF) return false;  // no subnormals or infinities here
  // Exactly halfway (only possible where 5^q is exact and small): round to even, not up.
  if (low <= 1 && q >= -4 && q <= 23 && (mantissa & 3) == 1 && (mantissa << shift) == high)
    mantissa &= ~std::uint64_t{1};
  mantissa += mantissa & 1;
  mantissa >>= 1;
  if (mantissa >= (std::uint64_t{2} << 52)) {
    mantissa = std::uint64_t{1} << 52;
    ++exponent;
  }
  mantissa &= ~(std::uint64_t{1} << 52);
  const std::uint64_t bits = mantissa | (static_cast<std::uint64_t>(exponent) << 52) |
                             (static_cast<std::uint64_t>(negative) << 63);
  value = std::bit_cast<double>(bits);
  return true;
}
#else
bool eisel_lemire(std::uint64_t, int, bool, double&) {
  return false;
}
#endif

}  // namespace

const char* parse_decimal_fast(const char* first, const char* last, double& value) {
  Decimal d;
  const char* end = scan_decimal(first, last, d);
  if (!end) return nullptr;
  if (d.m == 0) {
    value = d.negative ? -0.0 : 0.0;
    return end;
  }
  return clinger(d.m, d.exponent, d.negative, value) ||
                 eisel_lemire(d.m, d.exponent, d.negative, value)
             ? end
             : nullptr;
}

}  // namespace fg
