// JSON files of a case or rig: parsing with errors that name the file and line.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>

namespace fg {

// Parses a JSON file; a syntax error names the file and the line of the offending byte, a missing
// file names the file (InputError).
nlohmann::json parse_json_file(const std::filesystem::path& path);

}  // namespace fg
