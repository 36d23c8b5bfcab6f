// MPS particle interaction models (Koshizuka & Oka 1996, sec. II.B; seed paper eqs. 1-2).
// Each operator evaluates at particle i from the neighbours that pass `use(j)`, with the
// normalisation of the reference lattice (n0, lambda), so that it is exact on the initial
// lattice: the gradient for linear fields and the Laplacian for quadratic fields.
#pragma once
#include <cmath>
#include <cstddef>

#include "hywave/geometry/vec2.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/neighbors/neighbor_list.hpp"

namespace hywave::mps {

constexpr double kDim = 2.0;  ///< spatial dimension d

/// Number density n_i = sum_j w(|r_j - r_i|) (K&O 1996, eq. 4).
template <class Use>
double number_density_at(std::size_t i, std::span<const Vec2> pos, const NeighborList& nl,
                         double re, Use use) {
  const double re2 = re * re;
  double n = 0.0;
  for (std::uint32_t j : nl.of(i)) {
    if (!use(j)) continue;
    const double r2 = norm2(pos[j] - pos[i]);
    if (r2 < re2) n += re / std::sqrt(r2) - 1.0;
  }
  return n;
}

/// Gradient model, K&O 1996 eq. (12) / seed eq. (1) with the lattice value n0 in the denominator:
/// grad f_i = d/n0 sum_j (f_j - f_ref) (r_j - r_i) / |r_j - r_i|^2 w. `f_ref` is f_i for the plain
/// model, or the neighbourhood minimum for the stabilised pressure gradient (K&O 1996, eq. 13).
template <class Field, class Use>
Vec2 gradient_at(std::size_t i, std::span<const Vec2> pos, const NeighborList& nl, Field f,
                 double f_ref, double re, double n0, Use use) {
  const double re2 = re * re;
  Vec2 g{0.0, 0.0};
  for (std::uint32_t j : nl.of(i)) {
    if (!use(j)) continue;
    const Vec2 d = pos[j] - pos[i];
    const double r2 = norm2(d);
    if (r2 >= re2) continue;
    const double r = std::sqrt(r2);
    g += d * ((f(j) - f_ref) * (re / r - 1.0) / r2);
  }
  return g * (kDim / n0);
}

/// Laplacian model, K&O 1996 eq. (10) / seed eq. (2): lap f_i = 2d/(lambda n0) sum_j (f_j - f_i) w.
/// Works for scalars and Vec2 alike.
template <class T, class Field, class Use>
T laplacian_at(std::size_t i, std::span<const Vec2> pos, const NeighborList& nl, Field f,
               double re, double n0, double lambda, Use use) {
  const double re2 = re * re;
  const T fi = f(i);
  T acc{};
  for (std::uint32_t j : nl.of(i)) {
    if (!use(j)) continue;
    const double r2 = norm2(pos[j] - pos[i]);
    if (r2 >= re2) continue;
    acc += (f(j) - fi) * (re / std::sqrt(r2) - 1.0);
  }
  return acc * (2.0 * kDim / (lambda * n0));
}

}  // namespace hywave::mps
