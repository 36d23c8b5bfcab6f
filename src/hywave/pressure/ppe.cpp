#include "hywave/pressure/ppe.hpp"

#include <cmath>

#include "hywave/mps/operators.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

void detect_free_surface(ParticleSet& s, double n0, double beta) {
  const std::size_t n = s.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    s.surface[i] = s.kind[i] != Kind::Dummy && s.number_density[i] < beta * n0;
}

void keep_full_neighbourhoods_interior(ParticleSet& s, const NeighborList& nl, double re,
                                       int min_count) {
  const std::size_t n = s.size();
  const double re2 = re * re;
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i) {
    if (!s.surface[i]) continue;
    int count = 0;
    for (std::uint32_t j : nl.within(i, re)) {
      const double r2 = norm2(s.position[j] - s.position[i]);
      if (r2 < re2 && r2 > 0.0) ++count;
    }
    if (count >= min_count) s.surface[i] = false;
  }
}

int full_neighbourhood_count(const mps::ReferenceValues& ref, double ratio) {
  return static_cast<int>(std::ceil(ratio * ref.count0 - 1e-9));  // 0.85 x 28 = 23.8 -> 24
}

void assemble_ppe(const ParticleSet& s, const NeighborList& nl, const mps::ReferenceValues& ref,
                  const PressureParameters& p, double density, double gravity, double dt,
                  PpeSystem& sys) {
  const std::size_t n = s.size();
  sys.row_of.resize(n);
  sys.particle_of.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const bool unknown = s.kind[i] != Kind::Dummy && !s.surface[i];
    sys.row_of[i] = unknown ? static_cast<std::int32_t>(sys.particle_of.size()) : -1;
    if (unknown) sys.particle_of.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t rows = sys.particle_of.size();
  sys.row_id.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) sys.row_id[r] = s.id[sys.particle_of[r]];
  CsrMatrix& a = sys.a;
  a.rows = rows;
  a.row_start.resize(rows + 1);
  sys.b.resize(rows);
  sys.x.resize(rows);

  const double re2 = ref.re_lap * ref.re_lap;
  const auto& pos = s.position;
  // Pass 1: row lengths (diagonal + unknown neighbours inside re_lap).
  a.row_start[0] = 0;
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = sys.particle_of[r];
    std::uint32_t cnt = 1;
    for (std::uint32_t j : nl.of(i))
      if (sys.row_of[j] >= 0 && norm2(pos[j] - pos[i]) < re2) ++cnt;
    a.row_start[r + 1] = cnt;
  }
  for (std::size_t r = 0; r < rows; ++r) a.row_start[r + 1] += a.row_start[r];
  a.col.resize(a.row_start[rows]);
  a.val.resize(a.row_start[rows]);

  const double c = 2.0 * mps::kDim / (ref.lambda * ref.n0_lap) / density;
  const double inv_dt2 = 1.0 / (dt * dt);
  const double compress = p.compressibility * inv_dt2;
  const bool mixed = p.source == "mixed";
  // Source of row i: nd_weight (n*_i - n0) + div_weight sum_j w/r^2 (u_j - u_i).r_ij.
  const double nd_weight = p.relaxation / (dt * dt) / ref.n0;
  const double div_weight = mixed ? -(1.0 - p.relaxation) / dt * (mps::kDim / ref.n0) : 0.0;
  const double re_n2 = ref.re_n * ref.re_n;
  const double reach = std::max(ref.re_lap, ref.re_n);
  const bool compression_only = p.near_surface_density == "compression";
  const auto& vel = s.velocity;
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = sys.particle_of[r];
    bool near_surface = false;
    std::uint32_t k = a.row_start[r];
    const std::uint32_t diag = k++;
    double sum_w = 0.0;
    double hydro = 0.0;
    double inertia = 0.0;  // sum_j w a_j.(r_j - r_i) over dummies of accelerating walls
    double div =
        0.0;  // sum_j (u_j - u_i).r_ij / r^2 w, over all kinds (dummies carry wall velocity)
    mps::for_each_within(i, pos, nl.of(i), reach, ref.re_lap, [&](std::size_t j, Vec2 d,
                                                                   double r2, double rr,
                                                                   double w_lap) {
      if (r2 < re_n2) {
        if (mixed) div += dot(vel[j] - vel[i], d) * mps::weight(rr, ref.re_n) / r2;
        if (compression_only) near_surface = near_surface || s.surface[j];
      }
      if (r2 >= re2) return;
      const double w = rr < ref.re_lap ? w_lap : 0.0;  // mps::weight(rr, re_lap)
      if (s.kind[j] == Kind::Dummy) {
        // Dummy pressure extrapolated from i with the momentum balance of the wall's fluid:
        // P_j = P_i + rho g (z_i - z_j) - rho a_j.(r_j - r_i), a Neumann condition
        // dP/dn = rho (g - a).n at a wall accelerating with a; it goes to the right-hand side.
        hydro += w * (pos[i].z - pos[j].z);
        inertia += w * dot(s.acceleration[j], d);
        return;
      }
      sum_w += w;
      if (sys.row_of[j] >= 0) {
        a.col[k] = static_cast<std::uint32_t>(sys.row_of[j]);
        a.val[k] = -c * w;
        ++k;
      }
    });
    a.col[diag] = static_cast<std::uint32_t>(r);
    a.val[diag] = c * sum_w + compress;
    double dn = s.number_density[i] - ref.n0;
    if (compression_only && near_surface && dn < 0.0) dn = 0.0;
    sys.b[r] = c * density * (gravity * hydro - inertia) + nd_weight * dn + div_weight * div;
    sys.x[r] = s.pressure[i];
  }
}

void solid_response_rhs(const ParticleSet& s, const NeighborList& nl,
                        const mps::ReferenceValues& ref, const PressureParameters& p,
                        double density, double dt, std::span<const Vec2> acceleration,
                        const PpeSystem& sys, std::vector<double>& b) {
  const std::size_t rows = sys.particle_of.size();
  b.assign(rows, 0.0);
  const double c = 2.0 * mps::kDim / (ref.lambda * ref.n0_lap) / density;
  const bool mixed = p.source == "mixed";
  const double div_weight = mixed ? -(1.0 - p.relaxation) / dt * (mps::kDim / ref.n0) : 0.0;
  const double re2 = ref.re_lap * ref.re_lap, re_n2 = ref.re_n * ref.re_n;
  const auto& pos = s.position;
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = sys.particle_of[r];
    const Vec2 ui = acceleration[i] * dt;  // the velocity change the acceleration makes
    double inertia = 0.0, div = 0.0;
    for (std::uint32_t j : nl.of(i)) {
      const Vec2 d = pos[j] - pos[i];
      const double r2 = norm2(d);
      if (mixed && r2 < re_n2)
        div += dot(acceleration[j] * dt - ui, d) * mps::weight(std::sqrt(r2), ref.re_n) / r2;
      if (r2 < re2 && s.kind[j] == Kind::Dummy)
        inertia += mps::weight(std::sqrt(r2), ref.re_lap) * dot(acceleration[j], d);
    }
    b[r] = -c * density * inertia + div_weight * div;
  }
}

void scatter_pressure(const PpeSystem& sys, const PressureParameters& p, ParticleSet& s) {
  const std::size_t n = s.size();
  const bool clamp = p.negative == "clamp";
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t r = sys.row_of[i];
    double v = r >= 0 ? sys.x[r] : 0.0;
    if (clamp && v < 0.0) v = 0.0;
    s.pressure[i] = v;
  }
}

}  // namespace hywave::pressure
