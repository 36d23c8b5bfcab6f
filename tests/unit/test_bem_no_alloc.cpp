// LowerRegionSolver::solve() must not allocate after construction (per-step path of the hybrid
// MPS-BEM coupling). Counted by interposing malloc (glibc only; Eigen allocates through malloc).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "hywave/bem/mesh.hpp"
#include "hywave/bem/solver.hpp"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define HYWAVE_COUNT_MALLOC 1
namespace {
std::atomic<long> g_malloc_count{0};
}
extern "C" void* __libc_malloc(std::size_t);
// Forwards to glibc's allocator (free/realloc stay glibc's, so memory stays compatible).
extern "C" void* malloc(std::size_t n) {
  g_malloc_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
#endif

namespace hywave::bem {
namespace {

TEST(BemSolver, SolveDoesNotAllocate) {
#ifndef HYWAVE_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc";
#else
  LowerRegionSolver s(rectangular_lower_region(5.0, 0.5, 0.15, 100, 7));
  const Eigen::VectorXd phi = Eigen::VectorXd::Random(s.n_interface());
  const Eigen::VectorXd q = Eigen::VectorXd::Random(s.n_walls());
  const long before = g_malloc_count.load();
  for (int r = 0; r < 5; ++r) {
    s.solve(phi, q);
    s.solve(phi);
    const Vec2 v = s.interface_velocity_at(1.234);
    EXPECT_TRUE(is_finite(v));
  }
  EXPECT_EQ(g_malloc_count.load(), before);
  EXPECT_GT(before, 0);  // the counter does see the allocations of the constructor
#endif
}

}  // namespace
}  // namespace hywave::bem
