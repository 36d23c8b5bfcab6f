#include "hywave/particles/particle_set.hpp"

#include <fmt/format.h>

#include "hywave/io/checkpoint.hpp"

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

void ParticleSet::save_state(io::CheckpointWriter& w) const {
  static_assert(sizeof(Kind) == 1);
  w.begin_section("particles");
  w.i64s(id);
  w.u8s({reinterpret_cast<const std::uint8_t*>(kind.data()), kind.size()});
  w.i32s(group);
  w.vec2s(position);
  w.vec2s(velocity);
  w.vec2s(acceleration);
  w.f64s(pressure);
  w.f64s(number_density);
  w.u8s(surface);
}

void ParticleSet::load_state(io::CheckpointReader& r) {
  r.expect_section("particles");
  id = r.i64s();
  const std::vector<std::uint8_t> k = r.u8s();
  kind.resize(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (k[i] > static_cast<std::uint8_t>(Kind::Dummy))
      r.fail(fmt::format("checkpoint holds particle kind {}, which does not exist", k[i]));
    kind[i] = static_cast<Kind>(k[i]);
  }
  group = r.i32s();
  position = r.vec2s();
  velocity = r.vec2s();
  acceleration = r.vec2s();
  pressure = r.f64s();
  number_density = r.f64s();
  surface = r.u8s();
  const std::size_t n = id.size();
  if (kind.size() != n || group.size() != n || position.size() != n || velocity.size() != n ||
      acceleration.size() != n || pressure.size() != n || number_density.size() != n ||
      surface.size() != n)
    r.fail("checkpoint holds particle arrays of different sizes");
}

}  // namespace hywave
