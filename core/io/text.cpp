#include "core/io/text.hpp"

#include <charconv>
#include <cstdint>
#include <limits>

namespace fg {

std::string file_line(const std::filesystem::path& path, int line) {
  return path.string() + ":" + std::to_string(line);
}

namespace {

// Clinger's fast path: a decimal [-]digits[.digits][e[±]digits] whose digits form an integer
// m ≤ 2^53 and whose power of ten 10^k has |k| ≤ 22 is m·10^k or m/10^-k with both operands
// exact, so one IEEE multiplication or division gives the correctly rounded value — the one
// from_chars gives. Reads the longest such number at p and returns its end, or null (nothing
// decided) for anything else, which from_chars then reads.
const char* parse_decimal_fast(const char* p, const char* last, double& value) {
  static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr std::uint64_t kExactLimit = std::uint64_t{1} << 53;
  const bool negative = p < last && *p == '-';
  if (negative) ++p;
  std::uint64_t m = 0;
  int digits = 0, exponent = 0;
  auto digit = [](char c) { return static_cast<unsigned>(c - '0') < 10u; };
  for (; p < last && digit(*p); ++p, ++digits) {
    if (m > kExactLimit) return nullptr;
    m = 10 * m + static_cast<unsigned>(*p - '0');
  }
  if (p < last && *p == '.') {
    for (++p; p < last && digit(*p); ++p, ++digits, --exponent) {
      if (m > kExactLimit) return nullptr;
      m = 10 * m + static_cast<unsigned>(*p - '0');
    }
  }
  if (digits == 0 || m > kExactLimit) return nullptr;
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
    exponent += minus ? -e : e;
  }
  if (p < last && (*p == '.' || *p == 'e' || *p == 'E' || digit(*p))) return nullptr;
  if (exponent < -22 || exponent > 22) return nullptr;
  const double magnitude = exponent >= 0 ? static_cast<double>(m) * kPowers[exponent]
                                         : static_cast<double>(m) / kPowers[-exponent];
  value = negative ? -magnitude : magnitude;
  return p;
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
