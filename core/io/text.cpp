#include "core/io/text.hpp"

#include <charconv>

#include "core/io/fast_decimal.hpp"

namespace fg {

std::string file_line(const std::filesystem::path& path, int line) {
  return path.string() + ":" + std::to_string(line);
}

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
