// MPS weight function and the reference values of the initial lattice.
// Koshizuka & Oka 1996, eq. (3): w(r) = re/r - 1 for 0 < r < re, else 0.
#pragma once

namespace hywave::mps {

inline double weight(double r, double re) { return r < re ? re / r - 1.0 : 0.0; }

/// Reference values from a particle fully surrounded by the square lattice of spacing l0.
struct ReferenceValues {
  double l0 = 0.0;        ///< lattice spacing [m]
  double re_n = 0.0;      ///< influence radius of number density and gradient [m]
  double re_lap = 0.0;    ///< influence radius of the Laplacian [m]
  double n0 = 0.0;        ///< number density with re_n, K&O 1996 eq. (4) [-]
  double n0_lap = 0.0;    ///< number density with re_lap [-]
  double lambda = 0.0;    ///< K&O 1996 eq. (11): sum w r^2 / sum w, with re_lap [m^2]
  int count0 = 0;         ///< neighbours within re_n (28 at re_n = 3.1 l0) [-]
};

/// re_n and re_lap in units of l0.
ReferenceValues reference_values(double l0, double re_n_over_l0, double re_lap_over_l0);

}  // namespace hywave::mps
