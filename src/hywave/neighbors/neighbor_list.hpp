// Cell-list neighbour search, O(N) per rebuild.
//
// A uniform grid of square cells of side `cutoff` is laid over the particles' bounding box; a
// stable counting sort by cell gives the order in which the particle arrays are kept, so that
// the particles of a cell - and of three cells side by side - are contiguous in memory. The
// neighbour list is then a CSR structure (offsets + indices) holding, for each particle, every
// other particle closer than `cutoff`. Operators filter by their own influence radius; a cutoff
// larger than the largest radius (by a skin) lets one list serve several steps.
//
// MPS uses two radii (re_n ~ 2.1 l0 for number density and gradient, re_lap ~ 4 l0 for the
// Laplacian), so the list for the larger holds about four times the pairs the short-range
// operators need. An optional second, near list holds the pairs closer than `near_cutoff` (re_n
// plus the same skin), in the same order as the full list (a filtered subsequence), so an
// operator that sums over it adds exactly the terms it would add from the full list, in the same
// order: results are bitwise the same, at a quarter of the memory traffic.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hywave/geometry/vec2.hpp"

namespace hywave {

class NeighborList {
 public:
  /// Sort order by cell for `pos`: order()[k] is the particle to put at index k. Call, permute the
  /// particle arrays with order(), then build() on the permuted positions.
  void compute_cell_order(std::span<const Vec2> pos, double cutoff);
  const std::vector<std::uint32_t>& order() const { return order_; }

  /// Build the lists for positions already in cell order (as left by compute_cell_order + permute).
  /// Works for any order, only slower. With 0 < near_cutoff < cutoff the near list is built too.
  /// `skin`: how far apart two particles may come closer after the build while the lists are
  /// still used (both cutoffs include it); within() hands the near list out only for radii it
  /// then still covers.
  void build(std::span<const Vec2> pos, double cutoff, double near_cutoff = 0.0,
             double skin = 0.0);

  /// Every particle closer than cutoff() to particle i (at the positions of the build).
  std::span<const std::uint32_t> of(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  /// The smallest list that holds every neighbour closer than `radius`, now or after the
  /// particles have moved by up to the skin: the near list when radius + skin <= near_cutoff(),
  /// else the full one. Callers that sum over neighbours within `radius` still test the distance
  /// themselves.
  std::span<const std::uint32_t> within(std::size_t i, double radius) const {
    if (radius + skin_ <= near_cutoff_)
      return {near_indices_.data() + near_offsets_[i], near_indices_.data() + near_offsets_[i + 1]};
    return of(i);
  }
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t total_pairs() const { return indices_.size(); }
  double cutoff() const { return cutoff_; }
  double near_cutoff() const { return near_cutoff_; }  ///< 0 when there is no near list

 private:
  void bin(std::span<const Vec2> pos, double cutoff);

  double cutoff_ = 0.0;
  Vec2 origin_;
  long ncx_ = 0, ncz_ = 0;
  std::vector<std::uint32_t> cell_of_;     // per particle
  std::vector<std::uint32_t> cell_start_;  // per cell + 1, into sorted_
  std::vector<std::uint32_t> sorted_;      // particle indices sorted by cell
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> counts_;
  std::vector<std::uint32_t> indices_;
  double near_cutoff_ = 0.0;
  double skin_ = 0.0;
  std::vector<std::uint32_t> near_offsets_;
  std::vector<std::uint32_t> near_indices_;
};

}  // namespace hywave
