#include "clog/coupling/two_way_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <unordered_map>

#include "clog/core/error.hpp"

namespace clog::coupling {

TwoWayCoupling::TwoWayCoupling(fluid::GasSolver& gas, Simulation& simulation, std::shared_ptr<GridGasSampler> sampler,
                               drag::DragEffect& drag, CouplingSettings settings)
    : gas_(gas), sim_(simulation), sampler_(std::move(sampler)), drag_(drag), settings_(settings),
      kernel_(settings.kernel_half_width) {
  if (!sampler_) throw Error("TwoWayCoupling: sampler is a null pointer");
  require_in_range("TwoWayCoupling", "min_gas_fraction", settings.min_gas_fraction, 1e-3, 1.0);
  if (settings.max_substeps < 1) throw_out_of_range("TwoWayCoupling", "max_substeps", settings.max_substeps, ">= 1");
  const fluid::StaggeredGrid& g = gas_.grid();
  for (int d = 0; d < 3; ++d) {
    auto& mask = face_active_[static_cast<std::size_t>(d)];
    mask.assign(g.face_count(d), 0);
    for (std::size_t f = 0; f < g.face_count(d); ++f) mask[f] = gas_.stencil(d).unknown(f) >= 0 ? 1 : 0;
  }
  cell_active_.assign(g.cell_count(), 0);
  for (std::size_t c = 0; c < g.cell_count(); ++c) cell_active_[c] = gas_.solid_cell(c) ? 0 : 1;
  reaction_ = fluid::FaceField(g);
  coefficient_ = fluid::FaceField(g);
  solid_.assign(g.cell_count(), 0.0);
  phi_f_.assign(g.cell_count(), 1.0);
  phi_f_previous_.assign(g.cell_count(), 1.0);
  timer_gas_ = timers_.add("gas step (Eqs. 1-2)");
  timer_deposit_ = timers_.add("gas: deposition (Eq. 3, phi_f)");
}

void TwoWayCoupling::sort_particles_by_id() {
  const ParticleStore& p = sim_.particles();
  const std::size_t n = p.size();
  const auto ids = p.id();
  values_.resize(n);
  for (std::size_t i = 0; i < n; ++i) values_[i] = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius()[i], 3);
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<std::uint32_t>(i);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) { return ids[a] < ids[b]; });
}

void TwoWayCoupling::record_deposit() {
  const ParticleStore& p = sim_.particles();
  const std::size_t n = p.size();
  const auto ids = p.id();
  deposited_.resize(n);
  for (std::size_t j = 0; j < n; ++j) deposited_[j] = {ids[order_[j]], p.position()[order_[j]], values_[order_[j]]};
  std::fill(solid_.begin(), solid_.end(), 0.0);
  kernel_.deposit(gas_.grid(), -1, p.position(), values_, cell_active_, solid_);
}

void TwoWayCoupling::resume_deposit() {
  sampler_->refresh();  // the restored gas's vorticity
  sort_particles_by_id();
  record_deposit();
}

std::size_t TwoWayCoupling::update_gas_fraction() {
  const ParticleStore& p = sim_.particles();
  const auto ids = p.id();
  sort_particles_by_id();
  // The previous solid fraction as the next step's ∂φ_f/∂t must see it: the particles that appeared
  // since the last deposit (injected at the inlet) are added where they are now, those that
  // disappeared (removed at an open face) are taken out where they were. Their volume crossed the
  // boundary with them, so it displaces no gas inside the domain — otherwise each appearance is a
  // volume source V_p/Δt_f that the incompressible gas expels through the outlet within one fluid
  // step, a pressure pulse ρ_f X V_p/(A Δt_f²) (tests/coupling, "Particles entering a uniform flow").
  solid_previous_ = solid_;
  std::vector<Vec3>& changed_x = changed_positions_;
  std::vector<double>& changed_v = changed_values_;
  changed_x.clear();
  changed_v.clear();
  std::size_t k = 0;  // merge of the id-sorted previous and current sets
  for (std::uint32_t i : order_) {
    while (k < deposited_.size() && deposited_[k].id < ids[i]) {  // gone since the last deposit
      changed_x.push_back(deposited_[k].position);
      changed_v.push_back(-deposited_[k].volume);
      ++k;
    }
    if (k < deposited_.size() && deposited_[k].id == ids[i]) {
      ++k;
    } else {  // new since the last deposit
      changed_x.push_back(p.position()[i]);
      changed_v.push_back(values_[i]);
    }
  }
  for (; k < deposited_.size(); ++k) {
    changed_x.push_back(deposited_[k].position);
    changed_v.push_back(-deposited_[k].volume);
  }
  if (!changed_x.empty()) kernel_.deposit(gas_.grid(), -1, changed_x, changed_v, cell_active_, solid_previous_);
  record_deposit();
  std::size_t clamped = 0;
  auto gas_fraction = [&](double solid, bool count) {
    double phi_f = 1.0 - solid;
    if (phi_f < settings_.min_gas_fraction) {
      phi_f = settings_.min_gas_fraction;
      clamped += count;
    }
    return std::min(phi_f, 1.0);  // round-off of the add-and-remove above
  };
  for (std::size_t c = 0; c < solid_.size(); ++c) {
    phi_f_[c] = gas_fraction(solid_[c], true);
    phi_f_previous_[c] = gas_fraction(solid_previous_[c], false);
  }
  gas_.set_gas_fraction(phi_f_, phi_f_previous_);
  return clamped;
}

CoupledStepReport TwoWayCoupling::advance(double dt_fluid) {
  require_non_negative("TwoWayCoupling::advance", "dt_fluid", dt_fluid);
  if (dt_fluid == 0.0) {
    const double dt_p = sim_.time_step();
    const double limit = std::min(gas_.stable_time_step(), settings_.max_substeps * dt_p);
    dt_fluid = std::max(1.0, std::floor(limit / dt_p)) * dt_p;
  }
  CoupledStepReport report;
  report.fluid_time_step = dt_fluid;
  // 1. The gas with the gas fraction and drag reaction of the previous interval.
  {
    ScopedTimer timer(timers_, timer_gas_);
    report.gas = gas_.step(dt_fluid);
    sampler_->refresh();
  }
  // 2. The particles through Δt_f. Each particle's drag is averaged over the sub-steps it lived
  //    through and deposited once, at its mean position over them: the exchange stays exact
  //    (Σ I_fp V = Σ F), and the kernel is evaluated once per particle and fluid step instead of
  //    at every sub-step (the particles move ~0.1 h in a fluid step).
  const int n = std::max(1, static_cast<int>(std::lround(dt_fluid / sim_.time_step())));
  sums_.clear();
  slot_ids_.clear();
  Vec3 total = Vec3::Zero();
  for (int s = 0; s < n; ++s) {
    sim_.step();
    if (!settings_.two_way) continue;
    const ParticleStore& p = sim_.particles();
    const std::span<const Vec3> force = drag_.last_drag_forces();
    if (force.size() != p.size()) continue;  // no drag evaluated on this particle set
    const auto ids = p.id();
    const auto x = p.position();
    if (!std::equal(ids.begin(), ids.end(), slot_ids_.begin(), slot_ids_.end())) {
      // The set or its order changed (injection, removal, re-sorting): find each particle's sum by id.
      slot_of_id_.clear();
      for (std::size_t k = 0; k < sums_.size(); ++k) slot_of_id_.emplace(sums_[k].id, k);
      slot_.resize(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto [it, fresh] = slot_of_id_.emplace(ids[i], sums_.size());
        if (fresh) sums_.push_back({ids[i], Vec3::Zero(), x[i], Vec3::Zero(), 0});
        slot_[i] = it->second;
      }
      slot_ids_.assign(ids.begin(), ids.end());
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      DragSum& a = sums_[slot_[i]];
      a.force += force[i] / n;
      a.offset += sim_.domain().displacement(x[i], a.first_position);
      ++a.samples;
      total += force[i] / n;
    }
    if (s + 1 == n) {
      // B = ∂I_fp/∂v_f = Σ_p 3π μ_f d_p f_p K / V (Eq. 5 differentiated in v_f) at the end of the
      // interval: the gas step treats the drag's response to its own velocity implicitly.
      deposit_implicit_coefficient(p.position(), p.radius(), drag_.last_friction_factors());
    }
  }
  report.particle_steps = n;
  // 3. Deposit: I_fp (Eq. 3) and φ_f for the next fluid step.
  if (settings_.two_way) {
    ScopedTimer timer(timers_, timer_deposit_);
    mean_positions_.resize(sums_.size());
    mean_forces_.resize(sums_.size());
    for (std::size_t k = 0; k < sums_.size(); ++k) {
      mean_positions_[k] = sums_[k].first_position + sums_[k].offset / std::max(1, sums_[k].samples);
      mean_forces_[k] = sums_[k].force;
    }
    report.momentum_to_gas = hand_reaction_to_gas(mean_positions_, mean_forces_, total);
    report.clamped_cells = update_gas_fraction();
  }
  return report;
}

void TwoWayCoupling::deposit_implicit_coefficient(std::span<const Vec3> positions, std::span<const double> radii,
                                                  std::span<const double> friction) {
  const double mu = drag_.gas().viscosity;
  values_.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    values_[i] = 3.0 * std::numbers::pi * mu * 2.0 * radii[i] * (friction.size() == positions.size() ? friction[i] : 1.0);
  coefficient_.fill(0.0);
  for (int d = 0; d < 3; ++d)
    kernel_.deposit(gas_.grid(), d, positions, values_, face_active_[static_cast<std::size_t>(d)], coefficient_[d]);
}

double TwoWayCoupling::hand_reaction_to_gas(std::span<const Vec3> positions, std::span<const Vec3> forces,
                                           const Vec3& total) {
  reaction_.fill(0.0);
  values_.resize(positions.size());
  for (int d = 0; d < 3; ++d) {
    for (std::size_t i = 0; i < positions.size(); ++i) values_[i] = forces[i][d];
    kernel_.deposit(gas_.grid(), d, positions, values_, face_active_[static_cast<std::size_t>(d)], reaction_[d]);
  }
  gas_.interphase_momentum() = reaction_;
  if (settings_.implicit_drag) gas_.interphase_coefficient() = coefficient_;
  Vec3 on_grid = Vec3::Zero();
  for (int d = 0; d < 3; ++d)
    for (double v : reaction_[d]) on_grid[d] += v * gas_.grid().cell_volume();
  return total.norm() > 0 ? (on_grid - total).norm() / total.norm() : 0.0;
}

CoupledStepReport TwoWayCoupling::advance_with_particles_held(double dt_fluid) {
  require_positive("TwoWayCoupling::advance_with_particles_held", "dt_fluid", dt_fluid);
  CoupledStepReport report;
  report.fluid_time_step = dt_fluid;
  {
    ScopedTimer timer(timers_, timer_gas_);
    report.gas = gas_.step(dt_fluid);
    sampler_->refresh();
  }
  if (!settings_.two_way) return report;
  ScopedTimer timer(timers_, timer_deposit_);
  // The drag of the particles as they stand: the effect evaluated directly, into a scratch sink
  // (the particles are held, so the force moves nothing), no Simulation step.
  const ParticleStore& p = sim_.particles();
  held_force_.assign(p.size(), Vec3::Zero());
  const StepContext context{sim_.domain(), sim_.neighbors(), sim_.walls(), sim_.time(), sim_.time_step(),
                            sim_.step_count()};
  drag_.add_forces(context, p, ForceSink{held_force_, {}});
  const std::span<const Vec3> force = drag_.last_drag_forces();
  Vec3 total = Vec3::Zero();
  for (const Vec3& f : force) total += f;
  deposit_implicit_coefficient(p.position(), p.radius(), drag_.last_friction_factors());
  report.momentum_to_gas = hand_reaction_to_gas(p.position(), force, total);
  return report;
}

}  // namespace clog::coupling
