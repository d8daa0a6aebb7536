#include "samples/monotone_cubic.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace fg::samples {

MonotoneCubic::MonotoneCubic(std::vector<double> xs, std::vector<double> ys)
    : xs_(std::move(xs)), ys_(std::move(ys)) {
  const size_t n = xs_.size();
  if (n < 2 || ys_.size() != n) {
    throw InputError("MonotoneCubic: need at least 2 knots and as many values (got " +
                     std::to_string(n) + " knots, " + std::to_string(ys_.size()) + " values)");
  }
  std::vector<double> secant(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = xs_[i + 1] - xs_[i];
    if (!(h > 0.0)) {
      throw InputError("MonotoneCubic: knot " + std::to_string(i + 1) +
                       " is not greater than the one before");
    }
    secant[i] = (ys_[i + 1] - ys_[i]) / h;
  }
  slopes_.assign(n, 0.0);
  slopes_[0] = secant[0];
  slopes_[n - 1] = secant[n - 2];
  for (size_t i = 1; i + 1 < n; ++i) {
    // Harmonic mean of the neighbouring secants (weighted by the interval lengths); zero at an
    // extremum, which is what keeps the interpolant monotone.
    if (secant[i - 1] * secant[i] <= 0.0) continue;
    const double h0 = xs_[i] - xs_[i - 1], h1 = xs_[i + 1] - xs_[i];
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    slopes_[i] = (w0 + w1) / (w0 / secant[i - 1] + w1 / secant[i]);
  }
}

double MonotoneCubic::operator()(double x) const {
  if (x <= xs_.front()) return ys_.front() + slopes_.front() * (x - xs_.front());
  if (x >= xs_.back()) return ys_.back() + slopes_.back() * (x - xs_.back());
  const size_t i =
      static_cast<size_t>(std::upper_bound(xs_.begin(), xs_.end(), x) - xs_.begin()) - 1;
  const double h = xs_[i + 1] - xs_[i];
  const double t = (x - xs_[i]) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * ys_[i] + (t3 - 2 * t2 + t) * h * slopes_[i] +
         (-2 * t3 + 3 * t2) * ys_[i + 1] + (t3 - t2) * h * slopes_[i + 1];
}

}  // namespace fg::samples
