// MPS particle interaction models (Koshizuka & Oka 1996, sec. II.B; seed paper eqs. 1-2).
// Each operator evaluates at particle i from the neighbours that pass `use(j)`, with the
// normalisation of the reference lattice (n0, lambda), so that it is exact on the initial
// lattice: the gradient for linear fields and the Laplacian for quadratic fields.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>

#include "hywave/geometry/vec2.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/neighbors/neighbor_list.hpp"

namespace hywave::mps {

constexpr double kDim = 2.0;  ///< spatial dimension d

/// Visits the neighbours j of particle i in `list` with |r_j - r_i| < reach, in list order, as
/// f(j, d, r2, r, w): d = r_j - r_i, r2 = |d|^2, r = |d| and w = re/r - 1, the weight of K&O 1996
/// eq. (3) for radius re (the caller's; valid where r < re). A coincident pair (r2 = 0) is visited
/// too, with w infinite: callers skip it where it matters. The distances and weights of a block of
/// neighbours are computed first, in a loop without branches that the compiler vectorises (the
/// square root and division are most of an operator's cost; built with -fno-math-errno
/// -fno-trapping-math, which change no result), then the visits run in list order: sums come
/// out bit for bit as from a plain loop.
template <class F>
inline void for_each_within(std::size_t i, std::span<const Vec2> pos,
                            std::span<const std::uint32_t> list, double reach, double re, F&& f) {
  constexpr std::size_t kBlock = 32;
  double dx[kBlock], dz[kBlock], r2[kBlock], r[kBlock], w[kBlock];
  const double reach2 = reach * reach;
  const double xi = pos[i].x, zi = pos[i].z;  // components, not Vec2 copies: GCC vectorises them
  for (std::size_t b = 0; b < list.size(); b += kBlock) {
    const std::size_t m = std::min(kBlock, list.size() - b);
    const std::uint32_t* nb = list.data() + b;
    for (std::size_t k = 0; k < m; ++k) {
      dx[k] = pos[nb[k]].x - xi;
      dz[k] = pos[nb[k]].z - zi;
      r2[k] = dx[k] * dx[k] + dz[k] * dz[k];  // norm2(d), the same operations
      r[k] = std::sqrt(r2[k]);
      w[k] = re / r[k] - 1.0;
    }
    for (std::size_t k = 0; k < m; ++k)
      if (r2[k] < reach2) f(nb[k], Vec2{dx[k], dz[k]}, r2[k], r[k], w[k]);
  }
}

/// for_each_within over the neighbours within re, with the weight for re.
template <class F>
inline void for_each_within(std::size_t i, std::span<const Vec2> pos, const NeighborList& nl,
                            double re, F&& f) {
  for_each_within(i, pos, nl.within(i, re), re, re, std::forward<F>(f));
}

/// Number density n_i = sum_j w(|r_j - r_i|) (K&O 1996, eq. 4).
template <class Use>
double number_density_at(std::size_t i, std::span<const Vec2> pos, const NeighborList& nl,
                         double re, Use use) {
  double n = 0.0;
  for_each_within(i, pos, nl, re, [&](std::size_t j, Vec2, double, double, double w) {
    if (use(j)) n += w;
  });
  return n;
}

/// Gradient model, K&O 1996 eq. (12) / seed eq. (1) with the lattice value n0 in the denominator:
/// grad f_i = d/n0 sum_j (f_j - f_ref) (r_j - r_i) / |r_j - r_i|^2 w. `f_ref` is f_i for the plain
/// model, or the neighbourhood minimum for the stabilised pressure gradient (K&O 1996, eq. 13).
template <class Field, class Use>
Vec2 gradient_at(std::size_t i, std::span<const Vec2> pos, const NeighborList& nl, Field f,
                 double f_ref, double re, double n0, Use use) {
  Vec2 g{0.0, 0.0};
  for_each_within(i, pos, nl, re, [&](std::size_t j, Vec2 d, double r2, double, double w) {
    if (use(j)) g += d * ((f(j) - f_ref) * w / r2);
  });
  return g * (kDim / n0);
}

/// Laplacian model, K&O 1996 eq. (10) / seed eq. (2): lap f_i = 2d/(lambda n0) sum_j (f_j - f_i) w.
/// Works for scalars and Vec2 alike.
template <class T, class Field, class Use>
T laplacian_at(std::size_t i, std::span<const Vec2> pos, const NeighborList& nl, Field f,
               double re, double n0, double lambda, Use use) {
  const T fi = f(i);
  T acc{};
  for_each_within(i, pos, nl, re, [&](std::size_t j, Vec2, double, double, double w) {
    if (use(j)) acc += (f(j) - fi) * w;
  });
  return acc * (2.0 * kDim / (lambda * n0));
}

}  // namespace hywave::mps
