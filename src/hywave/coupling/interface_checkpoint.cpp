// Checkpoint of the MPS/BEM interface (interface.hpp): the state that outlives a time step.
// Kept apart from interface.cpp, the physics, so that the two change independently; a member
// of HybridInterface or SteadyFlowHighPass that carries information from one step to the next
// must be saved and loaded here, in the same order (and io::kCheckpointVersion bumped, so that
// older checkpoints are refused by their version rather than misread). Per-step layout (row
// and group particles, stencils, the implicit term) is rebuilt by begin_step and is not saved.
#include <fmt/format.h>

#include "hywave/coupling/interface.hpp"
#include "hywave/io/checkpoint.hpp"

namespace hywave::coupling {

namespace {
void save_vector(io::CheckpointWriter& w, const Eigen::VectorXd& v) {
  w.f64s({v.data(), static_cast<std::size_t>(v.size())});
}
void load_vector(io::CheckpointReader& r, Eigen::VectorXd& v, const char* what) {
  const std::vector<double> x = r.f64s();
  if (static_cast<Eigen::Index>(x.size()) != v.size())
    r.fail(fmt::format("checkpoint holds {} values of the interface's {} where this case has {}",
                       x.size(), what, v.size()));
  for (std::size_t k = 0; k < x.size(); ++k) v[static_cast<Eigen::Index>(k)] = x[k];
}
}  // namespace

void SteadyFlowHighPass::save_state(io::CheckpointWriter& w) const {
  w.begin_section("interface high-pass");
  w.f64(tau_);
  w.f64(window_);
  for (const auto* v : {&rate_mean_, &phi_mean_, &bin_rate_, &bin_phi_, &ring_rate_, &ring_phi_})
    w.f64s(*v);
  w.f64(bin_time_);
  w.i32(head_);
  w.i32(filled_);
}

void SteadyFlowHighPass::load_state(io::CheckpointReader& r) {
  r.expect_section("interface high-pass");
  tau_ = r.f64();
  window_ = r.f64();
  for (auto* v : {&rate_mean_, &phi_mean_, &bin_rate_, &bin_phi_, &ring_rate_, &ring_phi_}) {
    const std::size_t n = v->size();
    *v = r.f64s();
    if (v->size() != n) r.fail("checkpoint holds an interface filter of another size");
  }
  bin_time_ = r.f64();
  head_ = r.i32();
  filled_ = r.i32();
  if (head_ < 0 || head_ >= kBins || filled_ < 0 || filled_ > kBins)
    r.fail("checkpoint holds an interface filter ring position out of range");
}

void HybridInterface::save_state(io::CheckpointWriter& w) const {
  w.begin_section("interface");
  w.f64s(phi_);
  save_vector(w, phi_eigen_);  // what the last BEM solve was given
  save_vector(w, q_walls_);
  w.boolean(wall_flux_);
  w.f64(gravity_);
  w.f64s(rest_z_by_id_);
  w.f64s(slow_by_id_);
  w.f64(solve_s_);
  w.f64(exchange_s_);
  high_pass_.save_state(w);
}

void HybridInterface::load_state(io::CheckpointReader& r) {
  r.expect_section("interface");
  const std::size_t nodes = phi_.size();
  phi_ = r.f64s();
  if (phi_.size() != nodes)
    r.fail(fmt::format("checkpoint holds {} interface nodes where this case has {}", phi_.size(),
                       nodes));
  load_vector(r, phi_eigen_, "potential");
  load_vector(r, q_walls_, "wall fluxes");
  wall_flux_ = r.boolean();
  gravity_ = r.f64();
  rest_z_by_id_ = r.f64s();
  slow_by_id_ = r.f64s();
  solve_s_ = r.f64();
  exchange_s_ = r.f64();
  high_pass_.load_state(r);
  // The lower region's velocities of the last step (what velocity_at and the output read):
  // the same back-substitution on the same data gives them bit for bit.
  if (wall_flux_)
    bem_->solve(phi_eigen_, q_walls_);
  else
    bem_->solve(phi_eigen_);
}

}  // namespace hywave::coupling
