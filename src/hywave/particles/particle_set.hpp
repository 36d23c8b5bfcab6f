// The particles of an MPS simulation as a structure of arrays.
#pragma once
#include <cstdint>
#include <vector>

#include "hywave/geometry/vec2.hpp"

namespace hywave {

namespace io {
class CheckpointWriter;
class CheckpointReader;
}  // namespace io

/// What a particle is. Fluid particles move with the flow; wall particles sit on a solid surface,
/// take part in the pressure Poisson equation and carry the wall's velocity; dummy particles fill
/// the layers behind a wall so that wall and near-wall particles see a full number density
/// (Koshizuka et al. 1998, sec. 2.4); they carry no pressure.
enum class Kind : std::uint8_t { Fluid = 0, Wall = 1, Dummy = 2 };

inline const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Fluid: return "fluid";
    case Kind::Wall: return "wall";
    case Kind::Dummy: return "dummy";
  }
  return "?";
}

/// Structure of arrays. Every array has size(); permute() keeps them in step.
struct ParticleSet {
  std::vector<std::int64_t> id;      ///< stable identity across reorderings
  std::vector<Kind> kind;            ///< fluid / wall / dummy
  std::vector<std::int32_t> group;   ///< solid body a wall/dummy particle belongs to (-1: fixed)
  std::vector<Vec2> position;        ///< [m]
  std::vector<Vec2> velocity;        ///< [m/s]
  std::vector<Vec2> acceleration;    ///< of moving wall and dummy particles (zero otherwise) [m/s^2]
  std::vector<double> pressure;      ///< [Pa]
  std::vector<double> number_density;  ///< n_i, dimensionless (Koshizuka & Oka 1996, eq. 4)
  std::vector<std::uint8_t> surface;   ///< 1 when flagged free surface (n* < beta n0)

  std::size_t size() const { return position.size(); }

  void push_back(Kind k, Vec2 r, std::int32_t body = -1) {
    id.push_back(static_cast<std::int64_t>(id.size()));
    kind.push_back(k);
    group.push_back(body);
    position.push_back(r);
    velocity.push_back({0.0, 0.0});
    acceleration.push_back({0.0, 0.0});
    pressure.push_back(0.0);
    number_density.push_back(0.0);
    surface.push_back(0);
  }

  std::size_t count(Kind k) const {
    std::size_t c = 0;
    for (Kind x : kind) c += (x == k);
    return c;
  }

  /// Reorder every array so that new index i holds old particle order[i]. `scratch` buffers are
  /// reused between calls so that the step loop does not allocate.
  void permute(const std::vector<std::uint32_t>& order);

  /// Remove the particles whose flag is set, keeping the order of the rest.
  void remove_if(const std::vector<std::uint8_t>& remove);

  /// Every array, in its present order (a checkpoint; io/checkpoint.hpp). load_state replaces
  /// the whole set and throws InputError when the arrays read differ in size.
  void save_state(io::CheckpointWriter& w) const;
  void load_state(io::CheckpointReader& r);

 private:
  std::vector<std::int64_t> scratch_i64_;
  std::vector<std::int32_t> scratch_i32_;
  std::vector<Kind> scratch_kind_;
  std::vector<Vec2> scratch_vec_;
  std::vector<double> scratch_dbl_;
  std::vector<std::uint8_t> scratch_u8_;
};

}  // namespace hywave
