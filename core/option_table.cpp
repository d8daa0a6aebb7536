#include "core/option_table.hpp"

#include <charconv>

#include "core/error.hpp"

namespace fg {
namespace {

// The shortest text that reads back as x: a bound shows as it was written (0.1, 1e-06).
std::string format_bound(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

}  // namespace

int parse_spelling(std::span<const std::string_view> spellings, std::string_view text,
                   std::string_view parameter, std::string_view noun) {
  std::string all;
  for (std::size_t i = 0; i < spellings.size(); ++i) {
    if (spellings[i] == text) return static_cast<int>(i);
    all += (i ? " | " : "") + std::string(spellings[i]);
  }
  throw InputError(std::string(parameter) + ": '" + std::string(text) + "' is not a " +
                   std::string(noun) + " (" + all + ")");
}

void check_option_range(std::string_view name, const OptionRange& range, double value) {
  if (!(value >= range.min))
    throw InputError(std::string(name) + " must be ≥ " + format_bound(range.min));
  if (!(value <= range.max))
    throw InputError(std::string(name) + " must be ≤ " + format_bound(range.max));
}

}  // namespace fg
