// The descriptor table of RetargetOptions (core/option_table.hpp): every option once, with the
// stage that reads it, its range and its doc; the default is RetargetOptions' own. The nodes
// declare their parameters from it, and the report, the cache hashing, `facegraph retarget`'s
// flags and the validation follow it. Adding an option: a member of RetargetOptions, one entry in
// the table (core/retarget_options.cpp), and its use.
#pragma once

#include <span>
#include <string_view>

#include "core/option_table.hpp"
#include "core/retarget.hpp"

namespace fg {

// The stage of core/retarget_stages.hpp (one node each) that reads an option. The solve's options
// are also read by Shell Sculpt, whose greedy strategy re-solves. Choose: between two whole
// retargets (choose_by_held_out_error; the Choose Retarget node).
enum class RetargetStage { Match, Compare, Solve, Sculpt, Choose };

using RetargetOption = OptionDescriptor<RetargetOptions, RetargetStage>;

// Every option of RetargetOptions but the data ones (neutral_markers), in the order the nodes
// declare them.
std::span<const RetargetOption> retarget_option_table();

// Throws InputError naming the first option outside its range (retarget() and
// add_supplemental_shapes() both start with it).
void validate_retarget_options(const RetargetOptions& options);
// InputError unless `hz` is kAutoSmoothing or ≥ 0 (RetargetOptions::smoothing_hz: the range
// holds the values between them too).
void check_smoothing_hz(double hz);

// The spellings of the enum options, index = enum value (the node's choices, the CLI's values).
std::span<const std::string_view> option_spellings(ResidualMode);
std::span<const std::string_view> option_spellings(SupplementalStrategy);
std::span<const std::string_view> option_spellings(MarkerField);

}  // namespace fg
