// Node parameters: typed knobs with a default, an optional range or enum choices, a doc string
// and a UI hint. Their values take part in every output's cache key.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "graph/hash.hpp"

namespace fg::graph {

enum class ParamKind { Bool, Int, Double, String, Path, Enum, Doubles };

// Path and Enum values are strings; Doubles is a vector of doubles (e.g. a colour, a vector).
using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

const char* to_string(ParamKind kind);

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Double;
  ParamValue default_value = 0.0;
  std::optional<double> min;  // Int/Double (and every Doubles element)
  std::optional<double> max;
  std::vector<std::string> choices;  // Enum only
  std::string doc;
  std::string ui_hint;       // free-form for the editor: "slider", "file:*.obj", ...
  bool stamp_file = false;   // Path: the file's size and mtime join the cache key
  bool output_file = false;  // String: a file or folder the node writes (see writes_file())

  // Fluent construction: ParamSpec::real("gain", 1.0).range(0, 10).describe("...").
  static ParamSpec boolean(std::string name, bool value);
  static ParamSpec integer(std::string name, std::int64_t value);
  static ParamSpec real(std::string name, double value);
  static ParamSpec text(std::string name, std::string value);
  static ParamSpec path(std::string name, std::string value);
  static ParamSpec choice(std::string name, std::vector<std::string> choices, std::string value);
  static ParamSpec reals(std::string name, std::vector<double> value);
  ParamSpec& range(double lo, double hi);
  ParamSpec& describe(std::string text);
  ParamSpec& hint(std::string text);
  // For input files (Path): editing the file on disk changes the key, so after
  // Graph::refresh_files() only nodes whose files changed recompute. Leave it off for outputs.
  ParamSpec& track_file();
  // For outputs (a String naming what the node writes): a relative value resolves against the
  // graph's output folder (Graph::set_output_dir) when one is set, else stays as given.
  ParamSpec& writes_file();

  // Converts `value` to this parameter's representation (an Int given to a Double parameter is
  // widened, a whole Double given to an Int narrowed) and checks range and choices; throws
  // EditError with a message starting with `context` (e.g. "node 'Blur1' parameter 'radius'").
  ParamValue coerce(const ParamValue& value, const std::string& context) const;
};

// Parses command-line text ("--set name=value") as a value of `spec`: true/false/1/0/yes/no,
// integers, numbers, plain strings, comma-separated numbers for Doubles; then coerce()s it.
// Throws EditError starting with `context`.
ParamValue parse_param(const ParamSpec& spec, const std::string& text, const std::string& context);

void hash_param(Hasher& h, const ParamValue& value);
// Human-readable value for messages and the CLI: true, 3, 0.5, "text", [1, 2]. Numbers are the
// shortest text that reads back as the same double (format_real), so 0.1 shows as typed.
std::string format_param(const ParamValue& value);
std::string format_real(double value);  // "0.1", "1e-06", "300", "100000", "1e+16"

}  // namespace fg::graph
