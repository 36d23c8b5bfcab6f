// Convergence table of the lower-region BEM (hywave::bem::LowerRegionSolver) for the harmonic
// standing-wave field phi = cos(k x) cosh(k (z + h)), k = m pi / Lx, which has zero normal flux
// on x = 0, x = Lx and z = -h. phi is given on the interface z = -d; the computed interface flux
// is compared with the exact dphi/dz(x, -d) = k cos(k x) sinh(k (h - d)).
// Prints Markdown (for docs/VALIDATION.md) and, last, timings of a ~1500-element mesh.
//
// Usage: bem_convergence [Lx=5] [h=0.5] [d=0.15]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "hywave/bem/kernels.hpp"
#include "hywave/bem/mesh.hpp"
#include "hywave/bem/solver.hpp"

namespace {

using hywave::bem::kPi;

struct Result {
  int n_elements;
  double h_max;
  double err_flux;
  double err_u;
  double err_flux_interior;
};

hywave::bem::BoundaryMesh make_mesh(double lx, double h, double d, int n_interface) {
  const double dx = lx / n_interface;
  const int n_vertical = std::max(2, static_cast<int>(std::lround((h - d) / dx)));
  return hywave::bem::rectangular_lower_region(lx, h, d, n_interface, n_vertical);
}

Result run_case(double lx, double h, double d, int m, int n_interface) {
  const double k = m * kPi / lx;
  hywave::bem::LowerRegionSolver solver(make_mesh(lx, h, d, n_interface));
  const Eigen::VectorXd& x = solver.interface_x();
  Eigen::VectorXd phi(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) phi(i) = std::cos(k * x(i)) * std::cosh(k * (h - d));
  solver.solve(phi);
  double err_in = 0.0;
  double err = 0.0, err_u = 0.0, scale = k * std::sinh(k * (h - d));
  double scale_u = k * std::cosh(k * (h - d));
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double q_exact = k * std::cos(k * x(i)) * std::sinh(k * (h - d));
    const double u_exact = -k * std::sin(k * x(i)) * std::cosh(k * (h - d));
    err = std::max(err, std::abs(solver.interface_flux()(i) - q_exact));
    if (x(i) >= 0.1 * lx && x(i) <= 0.9 * lx) {
      err_in = std::max(err_in, std::abs(solver.interface_flux()(i) - q_exact));
    }
    err_u = std::max(err_u, std::abs(solver.interface_u()(i) - u_exact));
  }
  return {static_cast<int>(solver.mesh().size()), solver.mesh().max_length(), err / scale,
          err_u / scale_u, err_in / scale};
}

}  // namespace

int main(int argc, char** argv) {
  const double lx = argc > 1 ? std::atof(argv[1]) : 5.0;
  const double h = argc > 2 ? std::atof(argv[2]) : 0.5;
  const double d = argc > 3 ? std::atof(argv[3]) : 0.15;
  const std::vector<int> n_interface = {25, 50, 100, 200, 400, 800};

  std::printf("### BEM lower region: interface flux convergence (linear elements)\n\n");
  std::printf(
      "phi = cos(kx) cosh(k(z+h)), k = m pi / Lx, Lx = %g m, h = %g m, d = %g m. "
      "Errors are max over interface nodes (all, and interior: 0.1 Lx <= x <= 0.9 Lx), relative to "
      "the amplitude of the exact "
      "field (k sinh(k(h-d)) for dphi/dz, k cosh(k(h-d)) for dphi/dx).\n\n",
      lx, h, d);
  for (int m = 1; m <= 3; ++m) {
    std::printf("m = %d (k = %.6g 1/m)\n\n", m, m * kPi / lx);
    std::printf(
        "| elements | interface elements | h_max [m] | max rel. error dphi/dz | order | "
        "interior max rel. error dphi/dz | order | max rel. error dphi/dx | order |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    Result prev{};
    for (std::size_t i = 0; i < n_interface.size(); ++i) {
      const Result r = run_case(lx, h, d, m, n_interface[i]);
      if (i == 0) {
        std::printf("| %d | %d | %.4g | %.3e | - | %.3e | - | %.3e | - |\n", r.n_elements,
                    n_interface[i], r.h_max, r.err_flux, r.err_flux_interior, r.err_u);
      } else {
        const double lh = std::log(prev.h_max / r.h_max);
        std::printf("| %d | %d | %.4g | %.3e | %.2f | %.3e | %.2f | %.3e | %.2f |\n", r.n_elements,
                    n_interface[i], r.h_max, r.err_flux, std::log(prev.err_flux / r.err_flux) / lh,
                    r.err_flux_interior,
                    std::log(prev.err_flux_interior / r.err_flux_interior) / lh, r.err_u,
                    std::log(prev.err_u / r.err_u) / lh);
      }
      prev = r;
    }
    std::printf("\n");
  }

  // Timings of a production-size mesh: l0 = 0.005 m interface spacing.
  const int ni = static_cast<int>(std::lround(lx / 0.005));
  const int nv = static_cast<int>(std::lround((h - d) / 0.005));
  hywave::bem::LowerRegionSolver solver(hywave::bem::rectangular_lower_region(
      lx, h, d, ni, nv, 0, hywave::bem::MeshGrading{.vertical_ratio = 1.0, .bottom_ratio = 1.0}));
  Eigen::VectorXd phi = Eigen::VectorXd::Random(solver.n_interface());
  Eigen::VectorXd qw = Eigen::VectorXd::Zero(solver.n_walls());
  solver.solve(phi, qw);  // first call
  const int reps = 200;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) {
    phi(0) += 1e-3;
    solver.solve(phi, qw);
  }
  const double t_solve =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
  std::printf(
      "Timings (%zu elements, %d on the interface): assembly %.3f s, LU factorization "
      "%.3f s, solve() %.3f ms per step, rcond %.2e\n",
      solver.mesh().size(), solver.n_interface(), solver.assembly_seconds(),
      solver.factorization_seconds(), 1e3 * t_solve, solver.rcond());
  return 0;
}
