#include "hywave/pressure/csr_matrix.hpp"

#include "hywave/pressure/row_dot.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

void CsrMatrix::multiply(std::span<const double> x, std::span<double> y) const {
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t r = 0; r < rows; ++r) {
    y[r] = row_dot(val.data(), col.data(), x.data(), row_start[r], row_start[r + 1]);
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
