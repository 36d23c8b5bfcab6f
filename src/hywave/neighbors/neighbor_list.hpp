// Cell-list neighbour search, O(N) per rebuild.
//
// A uniform grid of square cells of side `cutoff` is laid over the particles' bounding box; a
// stable counting sort by cell gives the order in which the particle arrays are kept, so that
// the particles of a cell - and of three cells side by side - are contiguous in memory. The
// neighbour list is then a CSR structure (offsets + indices) holding, for each particle, every
// other particle closer than `cutoff`. Operators filter by their own influence radius; a cutoff
// larger than the largest radius (by a skin) lets one list serve several steps.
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
  /// Works for any order, only slower.
  void build(std::span<const Vec2> pos, double cutoff);

  std::span<const std::uint32_t> of(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t total_pairs() const { return indices_.size(); }
  double cutoff() const { return cutoff_; }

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
};

}  // namespace hywave
