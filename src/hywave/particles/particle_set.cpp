#include "hywave/particles/particle_set.hpp"

namespace hywave {

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(a.size());
  const std::size_t n = a.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) scratch[i] = a[order[i]];
  a.swap(scratch);
}

template <class T>
void compact(std::vector<T>& a, const std::vector<std::uint8_t>& remove) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!remove[i]) a[k++] = a[i];
  a.resize(k);
}
}  // namespace

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
  apply(id, order, scratch_i64_);
  apply(kind, order, scratch_kind_);
  apply(group, order, scratch_i32_);
  apply(position, order, scratch_vec_);
  apply(velocity, order, scratch_vec_);
  apply(acceleration, order, scratch_vec_);
  apply(pressure, order, scratch_dbl_);
  apply(number_density, order, scratch_dbl_);
  apply(surface, order, scratch_u8_);
}

void ParticleSet::remove_if(const std::vector<std::uint8_t>& remove) {
  compact(id, remove);
  compact(kind, remove);
  compact(group, remove);
  compact(position, remove);
  compact(velocity, remove);
  compact(acceleration, remove);
  compact(pressure, remove);
  compact(number_density, remove);
  compact(surface, remove);
}

}  // namespace hywave
