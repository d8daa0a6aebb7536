// Shape-preserving (Fritsch–Carlson / PCHIP) cubic interpolation of monotone 1D data: the sample
// faces map canonical coordinates to a character's landmarks with it, so a warp never folds.
#pragma once

#include <vector>

namespace fg::samples {

class MonotoneCubic {
 public:
  // xs: #K strictly increasing knots (K ≥ 2); ys: #K values, monotone for a monotone curve.
  // Throws InputError if the sizes differ, K < 2 or xs is not strictly increasing.
  MonotoneCubic(std::vector<double> xs, std::vector<double> ys);

  // C1 interpolant; outside [xs.front(), xs.back()] it continues along the end tangents.
  double operator()(double x) const;

 private:
  std::vector<double> xs_, ys_, slopes_;
};

}  // namespace fg::samples
