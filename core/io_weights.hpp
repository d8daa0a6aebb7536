// Weights CSV: a `frame` column, then one column per shape name.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "core/weights.hpp"

namespace fg {

// Reads a weights CSV. Throws InputError naming the file and line on a missing `frame` column,
// a row with the wrong number of fields, a non-numeric or non-finite value.
Weights read_weights_csv(const std::filesystem::path& path);

// Writes with max_digits10 digits, atomically.
void write_weights_csv(const std::filesystem::path& path, const Weights& weights);

}  // namespace fg
