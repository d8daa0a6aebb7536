// What retarget() works on: the source animation, the target rig, the markers and, when known,
// the truth. Its files on disk: core/io/retarget_case.hpp.
#pragma once

#include <optional>

#include "core/animation.hpp"
#include "core/markers.hpp"
#include "core/rig.hpp"

namespace fg {

struct RetargetCase {
  std::optional<Mesh> source_neutral;  // absent for marker-only sources
  Animation source;                    // FullMesh frames (#V_src×3) or MarkersOnly (#M×3)
  Rig target;                          // neutral + shapes; target.regions from regions.json
  MarkerSet markers;
  std::optional<Animation> truth;  // FullMesh frames of the target (#V_tgt×3), if known
};

}  // namespace fg
