// JSON files of a case or rig: parsing with errors that name the file and line.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace fg {

// Parses a JSON file; a syntax error names the file and the line of the offending byte, a missing
// file names the file (InputError).
nlohmann::json parse_json_file(const std::filesystem::path& path);

// The same for text already read (an edit about to be saved); messages name `path`.
nlohmann::json parse_json_text(const std::string& text, const std::filesystem::path& path);

}  // namespace fg
