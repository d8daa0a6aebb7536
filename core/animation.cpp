#include "core/animation.hpp"

#include "core/error.hpp"

namespace fg {

int Animation::find_marker(const std::string& name) const {
  for (size_t i = 0; i < marker_names.size(); ++i)
    if (marker_names[i] == name) return static_cast<int>(i);
  return -1;
}

void Animation::validate(const std::string& context) const {
  if (frames.empty()) throw InputError(context + ": the animation has no frames");
  if (frame_numbers.size() != frames.size()) {
    throw InputError(context + ": " + std::to_string(frame_numbers.size()) +
                     " frame numbers for " + std::to_string(frames.size()) + " frames");
  }
  if (!(fps > 0.0)) throw InputError(context + ": fps must be positive");
  const Eigen::Index rows = frames[0].rows();
  if (kind == Kind::MarkersOnly && marker_names.size() != static_cast<size_t>(rows)) {
    throw InputError(context + ": " + std::to_string(marker_names.size()) + " marker names for " +
                     std::to_string(rows) + " markers per frame");
  }
  for (size_t f = 0; f < frames.size(); ++f) {
    const std::string where = context + ": frame " + std::to_string(frame_numbers[f]);
    if (frames[f].rows() != rows) {
      throw InputError(where + " has " + std::to_string(frames[f].rows()) +
                       " points but the first frame has " + std::to_string(rows));
    }
    if (f > 0 && frame_numbers[f] <= frame_numbers[f - 1])
      throw InputError(where + " does not follow frame " + std::to_string(frame_numbers[f - 1]));
    require_finite(frames[f], where);
  }
}

}  // namespace fg
