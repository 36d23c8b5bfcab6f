// The inner product of one stored sparse row with a dense vector, the loop that the pressure
// solve's products and Gauss-Seidel sweeps spend their time in.
#pragma once
#include <cstdint>

namespace hywave::pressure {

/// sum_{k0 <= k < k1} val[k] x[col[k]], in double precision, accumulated in four partial sums
/// (entries k = k0 + 4m + q go to sum q, then (s0 + s1) + (s2 + s3)). One running sum makes the
/// loop wait on each addition in turn (a row of ~30 entries is a chain of ~30 dependent
/// additions); four independent chains let the processor overlap them. The order is fixed, so
/// the result depends only on the row, not on threads. V is float or double.
template <class V>
inline double row_dot(const V* val, const std::uint32_t* col, const double* x, std::uint32_t k0,
                      std::uint32_t k1) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::uint32_t k = k0;
  for (; k + 4 <= k1; k += 4) {
    s0 += double(val[k]) * x[col[k]];
    s1 += double(val[k + 1]) * x[col[k + 1]];
    s2 += double(val[k + 2]) * x[col[k + 2]];
    s3 += double(val[k + 3]) * x[col[k + 3]];
  }
  if (k < k1) s0 += double(val[k]) * x[col[k]], ++k;
  if (k < k1) s1 += double(val[k]) * x[col[k]], ++k;
  if (k < k1) s2 += double(val[k]) * x[col[k]];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace hywave::pressure
