// Measurements taken from the particles during a run: pressure at a point, free-surface
// elevation at an x, and the surge front.
#pragma once
#include <string>
#include <vector>

#include "hywave/io/case.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/particles/particle_set.hpp"

namespace hywave::probes {

/// Pressure at p: the w-weighted mean pressure of the fluid and wall particles within re_n
/// (the MPS weight of K&O 1996 eq. 3); 0 (atmospheric) when no such particle is near [Pa].
double pressure_at(const ParticleSet& s, const mps::ReferenceValues& ref, Vec2 p);

/// Free-surface elevation at x relative to z = 0: the top of the highest fluid particle within
/// one spacing either side of x (its centre plus l0/2, since each particle stands for a square of
/// side l0). The window is two spacings wide so that it always holds a particle of the top row,
/// however that row has shifted sideways [m]; NaN when no fluid particle is there.
double elevation_at(const ParticleSet& s, double l0, double x);

/// Surge front: the largest x reached by the fluid (particle centre plus l0/2) [m].
double front(const ParticleSet& s, double l0);

/// The probes of a case: its `probes` list followed by the elevation gauges of its `gauges` array
/// (named eta_<x in mm>).
std::vector<ProbeSpec> case_probes(const Case& c);

/// Evaluates every probe of a case.
class ProbeSet {
 public:
  ProbeSet(std::vector<ProbeSpec> specs, const mps::ReferenceValues& ref);
  const std::vector<ProbeSpec>& specs() const { return specs_; }
  std::vector<std::string> names() const;
  /// One value per probe, in the order of the case.
  void sample(const ParticleSet& s, std::vector<double>& values) const;
  /// probes.json: the definitions (name, kind, x, z).
  std::string definitions_json() const;

 private:
  std::vector<ProbeSpec> specs_;
  mps::ReferenceValues ref_;
};

}  // namespace hywave::probes
