#include "hywave/coupling/depth_continuation.hpp"

#include <stdexcept>

namespace hywave::coupling {
namespace {

/// W B D: the derivative stencil `d` (offsets -1, 0, 1) on a component of parity `odd_in`, then
/// the low-pass `bin` with the parity `odd_out` of the component the term changes, rows scaled
/// by `weight`.
Eigen::SparseMatrix<double, Eigen::RowMajor> assemble(int n, const double (&d)[3], bool odd_in,
                                                      const std::vector<double>& bin, bool odd_out,
                                                      const std::vector<double>& weight) {
  const int hb = static_cast<int>(bin.size() / 2);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(n) * bin.size() * 3);
  for (int k = 0; k < n; ++k) {
    const double wk = weight.empty() ? 1.0 : weight[static_cast<std::size_t>(k)];
    if (wk == 0.0) continue;
    for (int j = -hb; j <= hb; ++j) {
      double s1 = 1.0;
      const int m = reflected_index(k + j, n, odd_out, s1);
      const double b = wk * s1 * bin[static_cast<std::size_t>(j + hb)];
      for (int i = -1; i <= 1; ++i) {
        if (d[i + 1] == 0.0) continue;
        double s2 = 1.0;
        const int e = reflected_index(m + i, n, odd_in, s2);
        entries.emplace_back(k, e, b * s2 * d[i + 1]);
      }
    }
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> op(n, n);
  op.setFromTriplets(entries.begin(), entries.end());  // duplicates summed
  return op;
}

}  // namespace

DepthContinuation::DepthContinuation(std::size_t nodes, double h, int lowpass_width,
                                     const std::vector<double>& weight)
    : nodes_(nodes) {
  if (nodes < 3 || !(h > 0.0) || lowpass_width < 1 || lowpass_width % 2 == 0 ||
      (!weight.empty() && weight.size() != nodes))
    throw std::invalid_argument("DepthContinuation: needs >= 3 nodes, h > 0, an odd width");
  const int n = static_cast<int>(nodes);
  // Binomial weights C(2m, m + j) / 4^m.
  const int hb = lowpass_width / 2;
  std::vector<double> bin(static_cast<std::size_t>(2 * hb + 1));
  double c = 1.0, sum = 0.0;
  for (int j = -hb; j <= hb; ++j) {
    sum += bin[static_cast<std::size_t>(j + hb)] = c;
    c = c * (hb - j) / (hb + j + 1);
  }
  for (double& b : bin) b /= sum;
  const double d1[3] = {-0.5 / h, 0.0, 0.5 / h},
               d2[3] = {1.0 / (h * h), -2.0 / (h * h), 1.0 / (h * h)};
  constexpr bool odd = true, even = false;             // u is odd across the walls, w even
  wx_op_ = assemble(n, d1, even, bin, odd, weight);    // changes u
  uxx_op_ = assemble(n, d2, odd, bin, odd, weight);    // changes u
  ux_op_ = assemble(n, d1, odd, bin, even, weight);    // changes w
  wxx_op_ = assemble(n, d2, even, bin, even, weight);  // changes w
}

void DepthContinuation::prepare(const Eigen::VectorXd& u, const Eigen::VectorXd& w) {
  wx_.noalias() = wx_op_ * w;
  uxx_.noalias() = uxx_op_ * u;
  ux_.noalias() = ux_op_ * u;
  wxx_.noalias() = wxx_op_ * w;
}

}  // namespace hywave::coupling
