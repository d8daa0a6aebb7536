#include "core/io/json.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace fg {

namespace {

// Nesting deeper than this is refused while parsing: walks over the value (and dump() in
// messages) recurse, and a 100k-deep file would overflow the stack.
constexpr int kMaxJsonDepth = 256;

}  // namespace

nlohmann::json parse_json_file(const std::filesystem::path& path) {
  return parse_json_text(read_file(path), path);
}

nlohmann::json parse_json_text(const std::string& text, const std::filesystem::path& path) {
  using nlohmann::json;
  try {
    return json::parse(text, [&](int depth, json::parse_event_t, json&) {
      if (depth > kMaxJsonDepth)
        throw InputError(path.string() + ": malformed JSON (nested deeper than " +
                         std::to_string(kMaxJsonDepth) + " levels)");
      return true;
    });
  } catch (const json::parse_error& e) {
    const size_t byte = std::min(static_cast<size_t>(e.byte), text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
    throw InputError(path.string() + ":" + std::to_string(line) + ": malformed JSON (" + e.what() +
                     ")");
  } catch (const json::exception& e) {  // e.g. a number too large for a double (4e450)
    throw InputError(path.string() + ": malformed JSON (" + e.what() + ")");
  }
}

}  // namespace fg
