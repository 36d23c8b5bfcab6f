// The cell list gives exactly the brute-force neighbour sets, in any particle order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "hywave/neighbors/neighbor_list.hpp"

using namespace hywave;

namespace {
std::vector<std::vector<std::uint32_t>> brute_force(const std::vector<Vec2>& p, double cutoff) {
  std::vector<std::vector<std::uint32_t>> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j)
      if (i != j && norm2(p[j] - p[i]) < cutoff * cutoff) out[i].push_back(std::uint32_t(j));
  return out;
}
}  // namespace

TEST(NeighborList, EqualsBruteForceOnRandomCloud) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(-1.0, 2.0), uz(-0.5, 0.7);
  std::vector<Vec2> p(3000);
  for (auto& r : p) r = {ux(rng), uz(rng)};
  // A few exact duplicates and particles on cell edges.
  p[10] = p[11];
  p[12] = {0.0, 0.0};
  p[13] = {0.1, 0.0};
  const double cutoff = 0.1;
  NeighborList nl;
  nl.build(p, cutoff);
  const auto ref = brute_force(p, cutoff);
  std::size_t total = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto got = std::vector<std::uint32_t>(nl.of(i).begin(), nl.of(i).end());
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref[i]) << "particle " << i;
    total += got.size();
  }
  EXPECT_EQ(total, nl.total_pairs());
  EXPECT_GT(total, 10000u);  // the cloud is dense enough for the test to mean something
}

TEST(NeighborList, CellOrderGroupsParticlesAndKeepsAnswers) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec2> p(2000);
  for (auto& r : p) r = {u(rng), 0.5 * u(rng)};
  const double cutoff = 0.05;
  NeighborList nl;
  nl.compute_cell_order(p, cutoff);
  auto order = nl.order();
  ASSERT_EQ(order.size(), p.size());
  std::vector<Vec2> q(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) q[k] = p[order[k]];
  // order is a permutation
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
  nl.build(q, cutoff);
  const auto ref = brute_force(q, cutoff);
  for (std::size_t i = 0; i < q.size(); ++i) {
    auto got = std::vector<std::uint32_t>(nl.of(i).begin(), nl.of(i).end());
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref[i]);
  }
  // Consecutive particles after sorting are mostly in the same cell: close in space.
  std::size_t near = 0;
  for (std::size_t k = 1; k < q.size(); ++k) near += norm(q[k] - q[k - 1]) < 2 * cutoff;
  EXPECT_GT(near, q.size() * 8 / 10);
}

// The near list holds exactly the pairs closer than its cutoff, in the full list's order (so
// operators summing over it add the same terms in the same order); within() picks it only for
// radii it covers.
TEST(NeighborList, NearListIsTheOrderedSubsequenceWithinItsCutoff) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec2> p(2500);
  for (auto& r : p) r = {u(rng), 0.6 * u(rng)};
  p[5] = p[6];  // a coincident pair
  const double cutoff = 0.09, near = 0.05;
  NeighborList nl;
  nl.build(p, cutoff, near);
  EXPECT_EQ(nl.near_cutoff(), near);
  NeighborList skinned;
  skinned.build(p, cutoff, near, 0.01);
  const auto ref = brute_force(p, near);
  std::size_t total = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::uint32_t> expected;  // the full list filtered, order kept
    for (std::uint32_t j : nl.of(i))
      if (norm2(p[j] - p[i]) < near * near) expected.push_back(j);
    const auto got = nl.within(i, near);
    ASSERT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), expected) << "particle " << i;
    auto sorted = expected;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(sorted, ref[i]) << "particle " << i;
    total += got.size();
    // A radius beyond the near cutoff gets the full list.
    ASSERT_EQ(nl.within(i, 0.06).data(), nl.of(i).data());
    ASSERT_EQ(nl.within(i, 0.06).size(), nl.of(i).size());
    // With a skin the near list serves only radii that leave room for it (up to near - skin).
    ASSERT_EQ(skinned.within(i, 0.039).size(), got.size());
    ASSERT_EQ(skinned.within(i, near).data(), skinned.of(i).data());
  }
  EXPECT_GT(total, 5000u);
  // Without a near cutoff within() is the full list.
  nl.build(p, cutoff);
  EXPECT_EQ(nl.near_cutoff(), 0.0);
  EXPECT_EQ(nl.within(0, 0.01).size(), nl.of(0).size());
}
