// Compressed sparse row matrix whose buffers are reused between time steps.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace hywave::pressure {

struct CsrMatrix {
  std::size_t rows = 0;
  std::vector<std::uint32_t> row_start;  ///< rows + 1 entries
  std::vector<std::uint32_t> col;
  std::vector<double> val;

  /// y = A x, parallel over rows.
  void multiply(std::span<const double> x, std::span<double> y) const;
  /// d_r = A_rr (0 where the row stores no diagonal entry).
  void diagonal(std::span<double> d) const;
};

}  // namespace hywave::pressure
