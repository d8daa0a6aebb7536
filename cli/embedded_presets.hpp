// The sample presets compiled into the program, so that `facegraph retarget` runs the
// supplemental preset wherever the binary is installed (a farm node has no source tree).
#pragma once

#include <string_view>

namespace fg::cli {

// samples/supplemental_retarget.json as it was when the program was built.
std::string_view supplemental_preset_text();
// samples/mocap_retarget.json: the same for marker captures, retargeted with rigid and with
// expression-aware head stabilisation, Choose Retarget keeping one.
std::string_view mocap_preset_text();

}  // namespace fg::cli
