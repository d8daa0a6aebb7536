#include "core/io/text.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>

namespace fg {

std::string file_line(const std::filesystem::path& path, int line) {
  return path.string() + ":" + std::to_string(line);
}

namespace {

// A decimal [-]digits[.digits][e[±]digits] with at most 19 significant digits, read as the
// integer m of those digits and the power of ten k it is scaled by. Returns its end, or null when
// it is not one (too many digits, no digits, an exponent past ±10000): from_chars decides then.
struct Decimal {
  std::uint64_t m = 0;
  int exponent = 0;
  bool negative = false;
};

// The value of the eight ASCII digits at p, or false if they are not all digits: one 64-bit load
// and three multiplications (the SWAR trick of fast_float) where a loop takes a step per digit.
bool eight_digits(const char* p, std::uint64_t& value) {
  if constexpr (std::endian::native != std::endian::little) {
    return false;
  } else {
    std::uint64_t v = 0;
    std::memcpy(&v, p, sizeof v);
    if (((v & 0xF0F0F0F0F0F0F0F0) | (((v + 0x0606060606060606) & 0xF0F0F0F0F0F0F0F0) >> 4)) !=
        0x3333333333333333)
      return false;
    v -= 0x3030303030303030;
    v = v * 10 + (v >> 8);
    constexpr std::uint64_t kMask = 0x000000FF000000FF;
    value = ((v & kMask) * 0x000F424000000064 + ((v >> 16) & kMask) * 0x0000271000000001) >> 32;
    return true;
  }
}

const char* scan_decimal(const char* p, const char* last, Decimal& d) {
  d.negative = p < last && *p == '-';
  if (d.negative) ++p;
  int digits = 0, significant = 0;
  auto digit = [](char c) { return static_cast<unsigned>(c - '0') < 10u; };
  auto skip_zeros = [&](int step) {  // leading zeros, before any significant digit
    for (; p < last && *p == '0'; ++p, ++digits) d.exponent += step;
  };
  auto take_digits = [&](int step) {  // eight at a time while they fit 19 digits, then one
    std::uint64_t chunk = 0;
    for (; last - p >= 8 && significant <= 11 && eight_digits(p, chunk); p += 8) {
      d.m = 100000000 * d.m + chunk;
      significant += 8, digits += 8, d.exponent += 8 * step;
    }
    for (; p < last && digit(*p); ++p, ++significant, ++digits, d.exponent += step)
      d.m = 10 * d.m + static_cast<unsigned>(*p - '0');
  };
  skip_zeros(0);
  take_digits(0);
  if (p < last && *p == '.') {
    ++p;
    if (significant == 0) skip_zeros(-1);
    take_digits(-1);
  }
  if (digits == 0 || significant > 19) return nullptr;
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

// Clinger's fast path: m ≤ 2^53 and |k| ≤ 22 make m and 10^|k| exact doubles, so one IEEE
// multiplication or division gives the correctly rounded value — the one from_chars gives.
bool clinger(const Decimal& d, double& value) {
  static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (d.m > (std::uint64_t{1} << 53) || d.exponent < -22 || d.exponent > 22) return false;
  const double m = static_cast<double>(d.m);
  const double magnitude = d.exponent >= 0 ? m * kPowers[d.exponent] : m / kPowers[-d.exponent];
  value = d.negative ? -magnitude : magnitude;
  return true;
}

// The same one operation in x87 extended precision (64-bit significand), where every m of 19
// digits and 10^|k| with |k| ≤ 27 (5^27 < 2^64) are exact: the quotient or product L is
// correctly rounded to 64 bits, and rounding L to a double gives the correctly rounded double
// unless L lies exactly halfway between two doubles (its 11 bits below the double's are
// 10000000000), where the exact value may lie on either side: from_chars decides that case.
// The shortest round-trip spelling of a double has 17 digits about half the time, past Clinger.
bool extended(const Decimal& d, double& value) {
  if constexpr (std::numeric_limits<long double>::digits != 64 ||
                std::numeric_limits<long double>::radix != 2) {
    return false;
  } else {
    static constexpr long double kPowers[] = {1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,
                                              1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
                                              1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L,
                                              1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};
    // Whether long double arithmetic really keeps 64 bits here (valgrind, for one, emulates it
    // in 53; an x87 precision control set to 24 bits would round each operation short): 2^63 + 1
    // must survive a conversion and a rounded multiplication. Checked once.
    static const bool full_precision = [] {
      volatile std::uint64_t probe = (std::uint64_t{1} << 63) + 1;
      volatile long double one = 1.0L;
      return static_cast<long double>(probe) * one - 9223372036854775808.0L == 1.0L;
    }();
    if (!full_precision || d.m == 0 || d.exponent < -27 || d.exponent > 27) return false;
    const long double m = static_cast<long double>(d.m);
    const long double magnitude =
        d.exponent >= 0 ? m * kPowers[d.exponent] : m / kPowers[-d.exponent];
    std::uint64_t significand = 0;  // the x87 format's explicit 64-bit significand, first
    std::memcpy(&significand, &magnitude, sizeof significand);
    if ((significand & 0x7FF) == 0x400) return false;
    value = static_cast<double>(d.negative ? -magnitude : magnitude);
    return true;
  }
}

// The number at p by the fast paths above, or null (nothing decided) for from_chars to read.
const char* parse_decimal_fast(const char* p, const char* last, double& value) {
  Decimal d;
  const char* end = scan_decimal(p, last, d);
  if (!end) return nullptr;
  return clinger(d, value) || extended(d, value) ? end : nullptr;
}

}  // namespace

bool parse_double(std::string_view token, double& value) {
  if (token.empty()) return false;
  return parse_double_prefix(token.data(), token.data() + token.size(), value) ==
         token.data() + token.size();
}

const char* parse_double_prefix(const char* first, const char* last, double& value) {
  if (first == last) return nullptr;
  if (*first == '+') ++first;  // from_chars rejects a leading '+', OBJ writers emit it
  if (const char* end = parse_decimal_fast(first, last, value)) return end;
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc() ? end : nullptr;
}

bool parse_int(std::string_view token, int& value) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (*first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && end == last;
}

void append_double(std::string& out, double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;  // 64 characters always suffice for the shortest form of a double
  out.append(buffer, end);
}

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

namespace {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

std::vector<std::string_view> split_fields(std::string_view line, char separator) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t end = line.find(separator, start);
    std::string_view field =
        trim(line.substr(start, end == std::string_view::npos ? line.size() - start : end - start));
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
      field = field.substr(1, field.size() - 2);
    fields.push_back(field);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return fields;
}

bool is_blank(std::string_view line) {
  for (char c : line)
    if (c != ' ' && c != '\t' && c != '\r') return false;
  return true;
}

}  // namespace fg
