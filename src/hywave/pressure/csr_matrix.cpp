#include "hywave/pressure/csr_matrix.hpp"

#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

void CsrMatrix::multiply(std::span<const double> x, std::span<double> y) const {
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t r = 0; r < rows; ++r) {
    double s = 0.0;
    for (std::uint32_t k = row_start[r]; k < row_start[r + 1]; ++k) s += val[k] * x[col[k]];
    y[r] = s;
  }
}

void CsrMatrix::diagonal(std::span<double> d) const {
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    double v = 0.0;
    for (std::uint32_t k = row_start[r]; k < row_start[r + 1]; ++k)
      if (col[k] == r) v = val[k];
    d[r] = v;
  }
}

}  // namespace hywave::pressure
