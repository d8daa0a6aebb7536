// The fast path of parse_double (core/io/text.hpp) for the decimals mesh files hold: at most 19
// significant digits and a decimal exponent the exact 128-bit powers of five below cover, read
// correctly rounded (Eisel and Lemire's algorithm, as in fast_float), so bit for bit what
// std::from_chars reads. Anything else is left to from_chars. And the runs of digits both
// numbers and face indices are made of, read without a branch per digit.
#pragma once

#include <cstdint>

namespace fg {

// Appends the decimal digits at the start of [p, last) to m (m·10^n + their value, wrapping past
// 19 digits: callers count them) and returns where they end.
const char* take_digits(const char* p, const char* last, std::uint64_t& m);

// The decimal [-]digits[.digits][(e|E)[±]digits] at the start of [first, last) read into value;
// returns its end, or null when the fast path does not decide (no such decimal, more than 19
// significant digits, an exponent outside its range, a product too close to a rounding boundary).
const char* parse_decimal_fast(const char* first, const char* last, double& value);

}  // namespace fg
