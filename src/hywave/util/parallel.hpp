// OpenMP helpers whose results do not depend on scheduling: sums are formed per fixed chunk and
// combined in chunk order, so a run is bitwise reproducible for a given thread count.
#pragma once
#include <omp.h>

#include <array>
#include <cstddef>

namespace hywave::par {

/// Chunk of the dynamically scheduled loops over particles (or PPE rows) that visit each one's
/// neighbours. Their cost per item varies with its kind and surroundings (a fluid particle's
/// full neighbourhood against a dummy that is skipped, a free-surface row against an interior
/// one), and the particles are sorted by cell, so equal static blocks of a dam break or a channel
/// differ in work by 10-15 %. Each item writes only its own outputs, so the schedule does not
/// change any result.
inline constexpr int kNeighborChunk = 256;

/// First index of the contiguous block t of nt over n items, the fixed split of every loop that
/// must be reproducible for a given thread count: block t is [block_begin(n, t, nt),
/// block_begin(n, t + 1, nt)).
inline std::size_t block_begin(std::size_t n, int t, int nt) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
}

/// sum_{i<n} f(i), reproducible for a given thread count.
template <class F>
double sum(std::size_t n, F f) {
  constexpr int kMaxThreads = 256;
  std::array<double, kMaxThreads> partial{};
  const int nt = std::min(omp_get_max_threads(), kMaxThreads);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const int T = omp_get_num_threads();
    const std::size_t b = block_begin(n, t, T), e = block_begin(n, t + 1, T);
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += f(i);
    partial[t] = s;
  }
  double total = 0.0;
  for (int t = 0; t < nt; ++t) total += partial[t];
  return total;
}

}  // namespace hywave::par
