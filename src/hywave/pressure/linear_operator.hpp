// The matrix a pressure solver works on, seen only through products: the sparse PPE matrix alone,
// or that matrix plus the dense MPS/BEM interface term of an implicitly coupled hybrid run
// (coupling/interface.hpp), which is not symmetric.
#pragma once
#include <cstdint>
#include <span>

#include "hywave/pressure/csr_matrix.hpp"

namespace hywave::pressure {

class LinearOperator {
 public:
  virtual ~LinearOperator() = default;
  virtual std::size_t rows() const = 0;
  /// y = A x (y is overwritten).
  virtual void multiply(std::span<const double> x, std::span<double> y) const = 0;
  /// The diagonal of A, for Jacobi preconditioning (an approximation is enough).
  virtual void diagonal(std::span<double> d) const = 0;
  /// True when A is symmetric (then conjugate gradients apply).
  virtual bool symmetric() const = 0;
  /// The sparse matrix that A is, or whose sum with a small dense term A is: what an algebraic
  /// multigrid preconditioner is built on. Null for an operator known only through products.
  virtual const CsrMatrix* sparse_part() const { return nullptr; }
  /// A stable identity of each row across solves (the PPE's particle ids), which lets a
  /// preconditioner set up for an earlier system be reused on this one; empty when unknown.
  virtual std::span<const std::int64_t> row_keys() const { return {}; }
};

/// A CSR matrix as an operator; the PPE matrix is symmetric by construction (w_ij = w_ji).
class CsrOperator final : public LinearOperator {
 public:
  explicit CsrOperator(const CsrMatrix& a, bool symmetric = true,
                       std::span<const std::int64_t> row_keys = {})
      : a_(a), symmetric_(symmetric), keys_(row_keys) {}
  std::size_t rows() const override { return a_.rows; }
  void multiply(std::span<const double> x, std::span<double> y) const override {
    a_.multiply(x, y);
  }
  void diagonal(std::span<double> d) const override { a_.diagonal(d); }
  bool symmetric() const override { return symmetric_; }
  const CsrMatrix* sparse_part() const override { return &a_; }
  std::span<const std::int64_t> row_keys() const override { return keys_; }

 private:
  const CsrMatrix& a_;
  bool symmetric_;
  std::span<const std::int64_t> keys_;
};

}  // namespace hywave::pressure
