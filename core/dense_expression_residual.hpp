// The residual of a retargeted frame on the whole surface rather than at the markers, through a
// surface correspondence of the target onto the source.
#pragma once

#include <vector>

#include "core/mesh.hpp"
#include "core/surface_correspondence.hpp"

namespace fg {

// Dense residual on expression deltas at target vertices `vertices`:
//   (source frame − source neutral)(c(v)) − (prediction − deformed target neutral)(v)
// source_delta  #Vs×3 source frame − source neutral; predicted_delta  #Vt×3 deformed-target
// prediction − deformed-target neutral; `correspondence` maps target vertices onto the source.
// Returns #vertices×3. Taking deltas matters: the two neutrals agree only at the markers.
Positions dense_expression_residual(const SurfaceCorrespondence& correspondence,
                                    const Positions& source_delta, const Positions& predicted_delta,
                                    const std::vector<int>& vertices);

}  // namespace fg
