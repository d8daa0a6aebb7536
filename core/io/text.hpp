// Small text helpers shared by the line-based readers and writers (OBJ, CSV, TRC): exact number
// parsing and formatting, line and field splitting, "file:line" messages.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fg {

// "path:line" for messages (line is 1-based).
std::string file_line(const std::filesystem::path& path, int line);

// Parses the whole of `token` as a double (correctly rounded, std::from_chars). Accepts "nan" /
// "inf" so that callers can report them as non-finite rather than as unparsable. Returns false
// on anything else.
bool parse_double(std::string_view token, double& value);
// The number at the start of [first, last), as parse_double reads it; returns where it ends, or
// null when there is none (a reader then checks what follows).
const char* parse_double_prefix(const char* first, const char* last, double& value);

// Parses the whole of `token` as an int. Returns false on anything else (overflow included).
bool parse_int(std::string_view token, int& value);

// Appends the shortest decimal text that reads back as exactly `value` (never more than
// max_digits10 significant digits).
void append_double(std::string& out, double value);

// Splits `text` into lines (LF or CRLF; a final line without a newline counts).
std::vector<std::string_view> split_lines(std::string_view text);

// Splits one line at `separator`, trimming spaces, tabs and a trailing CR around each field.
// Double-quoted fields (CSV) are unquoted; quotes inside are not supported.
std::vector<std::string_view> split_fields(std::string_view line, char separator);

// True if the line is empty or holds only spaces, tabs and a CR.
bool is_blank(std::string_view line);

}  // namespace fg
