// Initial particle arrangement: fluid blocks and wall layers on one square lattice of spacing l0.
//
// Lattice points sit at cell centres ((i + 1/2) l0, (j + 1/2) l0). A wall polyline is the solid's
// surface: the lattice points on its solid side within `layers` spacings become the wall layer
// (first spacing, these take part in the pressure equation) and dummy layers behind it
// (Koshizuka et al. 1998, sec. 2.4). Fluid fills the lattice points inside the fluid blocks that
// are not solid. Because the wall row then lies l0/2 behind the polyline and the first fluid row
// l0/2 in front of it, the polyline is where the fluid sees its wall.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hywave/io/case.hpp"
#include "hywave/particles/particle_set.hpp"

namespace hywave::geometry {

/// Solid groups: wall and dummy particles of a group move together. Fixed walls are kFixed.
constexpr std::int32_t kFixed = -1;
constexpr std::int32_t kInterfaceGroup = 0;  ///< the MPS/BEM interface row and its dummies
constexpr std::int32_t kWaveMakerGroup = 1;  ///< the wave maker: plunger wedge or paddle
constexpr std::int32_t kBodyGroupBase = 2;   ///< body b of the case is group kBodyGroupBase + b

/// The hull of a body at t = 0: its rest hull rotated by initial_angle about the centre of
/// gravity and moved by initial_offset [m].
std::vector<Vec2> placed_hull(const BodySpec& b);

/// Layers needed behind a wall so that wall particles and the fluid next to them see a full
/// neighbourhood for both influence radii (given in units of l0).
int default_wall_layers(double re_number_density, double re_laplacian);

/// The walls a case describes: its geometry.walls, plus for a channel the end walls and bottom
/// (or, in a hybrid run, the interface row at z = -d), plus the wave maker (a plunger's wedge,
/// or a piston / flap paddle replacing the left wall down to its hinge) and the bodies; each with the
/// group its particles belong to.
struct SolidOutline {
  WallSpec wall;
  std::int32_t group = kFixed;
};
std::vector<SolidOutline> solid_outlines(const Case& c);

/// Edges of a body's hull at t = 0 that run along a row or column of lattice points (an odd
/// multiple of l0/2): the fluid sees such an edge half a spacing further out. Returns a
/// description of each, empty when none.
std::vector<std::string> hull_edges_on_lattice(const BodySpec& b, double l0);

/// The fluid blocks of a case: geometry.fluid, or the channel's water above the bottom (or above
/// the interface in a hybrid run).
std::vector<FluidBlock> fluid_blocks(const Case& c);

/// The most lattice points the initial arrangement may visit: generate_particles scans the
/// bounding box of each fluid block and of each wall's particle band, so this bounds both the
/// particle count and the work of building them. 5e7 points is far beyond what a 2D MPS run
/// can afford (about 10^7 particles in a channel) and keeps a refused case from first
/// allocating gigabytes.
constexpr double kMaxLatticePoints = 5e7;
/// Lattice indices are kept within this many spacings of the origin (exact in a double).
constexpr double kMaxLatticeIndex = 1e12;

/// The number of lattice points generate_particles would visit for `c` (the sum over the boxes
/// it scans), computed in floating point without building anything; +inf when a box reaches
/// beyond kMaxLatticeIndex spacings from the origin or a coordinate is not finite.
double lattice_points_scanned(const Case& c);

/// Build the particles of a case. Throws InputError (naming the case file and the block's line)
/// when a fluid block holds no particle, a wall's solid side cannot be decided, or
/// lattice_points_scanned(c) exceeds kMaxLatticePoints (checked before anything is allocated).
ParticleSet generate_particles(const Case& c);

}  // namespace hywave::geometry
