#include "hywave/neighbors/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hywave/util/parallel.hpp"

namespace hywave {

void NeighborList::bin(std::span<const Vec2> pos, double cutoff) {
  cutoff_ = cutoff;
  const std::size_t n = pos.size();
  Vec2 lo = n ? pos[0] : Vec2{}, hi = lo;
  for (Vec2 p : pos) {
    lo = {std::min(lo.x, p.x), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.z, p.z)};
  }
  origin_ = lo;
  ncx_ = static_cast<long>((hi.x - lo.x) / cutoff) + 1;
  ncz_ = static_cast<long>((hi.z - lo.z) / cutoff) + 1;
  if (double(ncx_) * double(ncz_) > 4.0e8)
    throw std::runtime_error("neighbour grid too large: particles spread over a huge domain");
  const std::size_t ncell = static_cast<std::size_t>(ncx_ * ncz_);
  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = std::min(ncx_ - 1, static_cast<long>((pos[i].x - lo.x) / cutoff));
    const long cz = std::min(ncz_ - 1, static_cast<long>((pos[i].z - lo.z) / cutoff));
    cell_of_[i] = static_cast<std::uint32_t>(cx + cz * ncx_);
  }
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  counts_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[counts_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighborList::compute_cell_order(std::span<const Vec2> pos, double cutoff) {
  bin(pos, cutoff);
  order_ = sorted_;
}

void NeighborList::build(std::span<const Vec2> pos, double cutoff, double near_cutoff,
                         double skin) {
  bin(pos, cutoff);
  skin_ = skin;
  const std::size_t n = pos.size();
  const double c2 = cutoff * cutoff;
  const bool with_near = near_cutoff > 0.0 && near_cutoff < cutoff;
  const double n2 = with_near ? near_cutoff * near_cutoff : 0.0;
  offsets_.resize(n + 1);
  counts_.resize(n);
  near_offsets_.resize(with_near ? n + 1 : 0);

  // Visit the 3x3 block of cells around particle i; each row of three cells is one contiguous
  // range of sorted_, so the candidates come in ascending cell order (deterministic). f(j, r2).
  auto for_each_candidate = [&](std::size_t i, auto&& f) {
    const long c = cell_of_[i];
    const long cx = c % ncx_, cz = c / ncx_;
    const long x0 = std::max(0L, cx - 1), x1 = std::min(ncx_ - 1, cx + 1);
    for (long z = std::max(0L, cz - 1); z <= std::min(ncz_ - 1, cz + 1); ++z) {
      const std::uint32_t b = cell_start_[x0 + z * ncx_], e = cell_start_[x1 + z * ncx_ + 1];
      for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t j = sorted_[k];
        if (j == i) continue;
        const double r2 = norm2(pos[j] - pos[i]);
        if (r2 < c2) f(j, r2);
      }
    }
  };

  // Pass 1: the lengths of both lists, in one visit; pass 2: their entries. The near list is the
  // full one's subsequence within near_cutoff, in the same order.
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t cnt = 0, near = 0;
    for_each_candidate(i, [&](std::uint32_t, double r2) {
      ++cnt;
      near += r2 < n2;
    });
    counts_[i] = cnt;
    if (with_near) near_offsets_[i + 1] = near;
  }
  offsets_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + counts_[i];
  indices_.resize(offsets_[n]);
  if (with_near) {
    near_offsets_[0] = 0;
    for (std::size_t i = 0; i < n; ++i) near_offsets_[i + 1] += near_offsets_[i];
    near_indices_.resize(near_offsets_[n]);
  }
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = offsets_[i];
    std::uint32_t m = with_near ? near_offsets_[i] : 0;
    for_each_candidate(i, [&](std::uint32_t j, double r2) {
      indices_[k++] = j;
      if (r2 < n2) near_indices_[m++] = j;
    });
  }
  near_cutoff_ = with_near ? near_cutoff : 0.0;
}

}  // namespace hywave
