#include "hywave/mps/kernel.hpp"

#include <cmath>

namespace hywave::mps {

ReferenceValues reference_values(double l0, double re_n_over_l0, double re_lap_over_l0) {
  ReferenceValues ref;
  ref.l0 = l0;
  ref.re_n = re_n_over_l0 * l0;
  ref.re_lap = re_lap_over_l0 * l0;
  const long m = static_cast<long>(std::ceil(std::max(re_n_over_l0, re_lap_over_l0))) + 1;
  double wr2 = 0.0;
  for (long j = -m; j <= m; ++j)
    for (long i = -m; i <= m; ++i) {
      if (i == 0 && j == 0) continue;
      const double r = l0 * std::sqrt(double(i * i + j * j));
      ref.n0 += weight(r, ref.re_n);
      if (r < ref.re_n) ++ref.count0;
      const double wl = weight(r, ref.re_lap);
      ref.n0_lap += wl;
      wr2 += wl * r * r;
    }
  ref.lambda = wr2 / ref.n0_lap;
  return ref;
}

}  // namespace hywave::mps
