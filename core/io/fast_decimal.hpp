// The fast path of parse_double (core/io/text.hpp) for the decimals mesh files hold: at most 19
// significant digits and a decimal exponent the exact 128-bit powers of five below cover, read
// correctly rounded (Clinger's one exact operation where it holds, else Eisel and Lemire's
// 128-bit product, as in fast_float), so bit for bit what
// std::from_chars reads. Anything else is left to from_chars. And the runs of digits both
// numbers and face indices are made of, read without a branch per digit.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

namespace fg {

// Appends the decimal digits at the start of [p, last) to m (m·10^n + their value, wrapping past
// 19 digits: callers count them) and returns where they end. Inline: it runs once or twice per
// number or face index, where a call costs as much as the work.
//
// Eight bytes at a time (SWAR, as fast_float reads eight digits: one load, a few shifts and
// multiplications), the count of leading digits in each found from where the first non-digit
// byte is, so no branch depends on how many digits there are; one at a time within 8 bytes of
// `last`.
inline const char* take_digits(const char* p, const char* last, std::uint64_t& m) {
  static constexpr std::uint64_t kPowers[] = {1,      10,      100,      1000,     10000,
                                              100000, 1000000, 10000000, 100000000};
  if constexpr (std::endian::native == std::endian::little) {
    while (last - p >= 8) {
      std::uint64_t v = 0;
      std::memcpy(&v, p, sizeof v);
      // A byte is a digit iff its high nibble is 3 and adding 6 keeps it 3 (a carry out of a
      // byte only disturbs the next, after a non-digit already).
      const std::uint64_t not_digits =
          ((v & 0xF0F0F0F0F0F0F0F0) ^ 0x3030303030303030) |
          (((v + 0x0606060606060606) & 0xF0F0F0F0F0F0F0F0) ^ 0x3030303030303030);
      const int n = not_digits == 0 ? 8 : std::countr_zero(not_digits) / 8;
      if (n == 0) return p;
      // The n digits, as the top bytes of a word of eight whose first ones are zeros.
      v = (v - 0x3030303030303030) << (8 * (8 - n));
      v = v * 10 + (v >> 8);
      constexpr std::uint64_t kMask = 0x000000FF000000FF;
      const std::uint64_t value =
          ((v & kMask) * 0x000F424000000064 + ((v >> 16) & kMask) * 0x0000271000000001) >> 32;
      m = m * kPowers[n] + value;
      p += n;
      if (n < 8) return p;
    }
  }
  for (; p < last && static_cast<unsigned>(*p - '0') < 10u; ++p)
    m = 10 * m + static_cast<unsigned>(*p - '0');
  return p;
}

// The decimal [-]digits[.digits][(e|E)[±]digits] at the start of [first, last) read into value;
// returns its end, or null when the fast path does not decide (no such decimal, more than 19
// significant digits, an exponent outside its range, a product too close to a rounding boundary).
const char* parse_decimal_fast(const char* first, const char* last, double& value);

}  // namespace fg
