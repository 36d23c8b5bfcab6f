// The Jacobi preconditioner (the AMG one, which needs hypre, is in amg_preconditioner.cpp).
#include "hywave/pressure/preconditioner.hpp"

#include "hywave/io/checkpoint.hpp"

namespace hywave::pressure {

namespace {
class Jacobi final : public Preconditioner {
 public:
  std::string name() const override { return "jacobi"; }
  void setup(const LinearOperator& a) override { jacobi_inverse(a, inv_diag_); }
  void save_state(io::CheckpointWriter& w) const override { w.begin_section("jacobi"); }
  void load_state(io::CheckpointReader& r) override { r.expect_section("jacobi"); }
  void apply(std::span<const double> r, std::span<double> z) override {
    const std::size_t n = inv_diag_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) z[i] = inv_diag_[i] * r[i];
  }

 private:
  std::vector<double> inv_diag_;
};
}  // namespace

void jacobi_inverse(const LinearOperator& a, std::vector<double>& inv_diag) {
  const std::size_t n = a.rows();
  inv_diag.resize(n);
  a.diagonal(inv_diag);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) inv_diag[i] = inv_diag[i] > 0 ? 1.0 / inv_diag[i] : 1.0;
}

std::unique_ptr<Preconditioner> make_jacobi_preconditioner() { return std::make_unique<Jacobi>(); }

}  // namespace hywave::pressure
