// Multi-rate particle stepping of Simulation (the rules: clog/core/multi_rate.hpp).

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/simulation.hpp"

namespace clog {

namespace {

// x += h v (wrapped) and, with orientations, q ← exp(h Ω/2) q: one particle's drift.
void drift_one(ParticleStore& p, const Domain& domain, std::size_t i, double h) {
  auto x = p.position();
  x[i] += h * p.velocity()[i];
  domain.wrap(x[i]);
  if (!p.has(OptionalField::orientation)) return;
  const Vec3& w = p.angular_velocity()[i];
  const double angle = w.norm() * h;
  if (angle == 0.0) return;
  auto q = p.orientation();
  q[i] = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized())) * q[i]).normalized();
}

}  // namespace

void Simulation::compute_slow_forces(double t, std::uint64_t step) {
  std::fill(particles_.force().begin(), particles_.force().end(), Vec3::Zero());
  if (particles_.has(OptionalField::torque))
    std::fill(particles_.torque().begin(), particles_.torque().end(), Vec3::Zero());
  const StepContext context{domain_, neighbors_ ? &*neighbors_ : nullptr, walls_, t, params_.time_step, step};
  effects_.add_forces(EffectRate::particle, context, particles_, {particles_.force(), particles_.torque()}, timers_);
}

void Simulation::compute_fast_forces(const CollisionSet& set, double t, std::uint64_t step, double dt) {
  auto F = particles_.collision_force();
  auto M = particles_.collision_torque();
  for (std::uint32_t i : set.members) F[i] = M[i] = Vec3::Zero();
  if (set.members.empty()) return;
  const StepContext context{domain_, neighbors_ ? &*neighbors_ : nullptr, walls_, t, dt, step, &set};
  const bool torque = particles_.has(OptionalField::torque);
  effects_.add_forces(EffectRate::collision, context, particles_, {F, torque ? M : std::span<Vec3>{}}, timers_);
}

void Simulation::rest_calm_particles() {
  const MultiRateParams& mr = params_.multi_rate;
  if (!mr.resting) return;
  ScopedTimer timer(timers_, timer_classify_);
  auto flags = particles_.flags();
  auto v = particles_.velocity();
  auto w = particles_.angular_velocity();
  auto rest = particles_.rest_state();
  const auto r = particles_.radius();
  const auto F = particles_.force();
  const auto M = particles_.torque();
  const auto Fc = particles_.collision_force();
  const auto Mc = particles_.collision_torque();
  const bool torque = particles_.has(OptionalField::torque);
  const double vr2 = mr.rest_speed * mr.rest_speed, fr2 = mr.rest_force * mr.rest_force;
  for (std::uint32_t i : members_) {
    // Touching: some contact acts on it (a contact with exactly zero force is not met in practice).
    const bool touching = Fc[i] != Vec3::Zero();
    const Vec3 net = Fc[i] + F[i];
    const Vec3 net_torque = torque ? Vec3(Mc[i] + M[i]) : Vec3::Zero();
    const double r2 = r[i] * r[i];
    const bool calm = touching && v[i].squaredNorm() < vr2 && w[i].squaredNorm() * r2 < vr2 &&
                      net.squaredNorm() < fr2 && net_torque.squaredNorm() < fr2 * r2;
    RestState& s = rest[i];
    s.calm_steps = calm ? s.calm_steps + 1 : 0;
    if (s.calm_steps < std::uint32_t(mr.rest_steps)) continue;
    // At rest: still, and its slow load recorded (that of the step's start, which it carried).
    v[i] = Vec3::Zero();
    w[i] = Vec3::Zero();
    s.load_force = F[i];
    s.load_torque = torque ? M[i] : Vec3::Zero();
    flags[i] |= flag_at_rest;
    ++stats_.rested;
  }
}

void Simulation::classify() {
  ScopedTimer timer(timers_, timer_classify_);
  const MultiRateParams& mr = params_.multi_rate;
  const std::size_t n = particles_.size();
  auto flags = particles_.flags();
  const auto x = particles_.position();
  const auto v = particles_.velocity();
  const auto w = particles_.angular_velocity();
  const auto r = particles_.radius();
  const double dt = params_.time_step;
  if (contact_pad_ == 0.0) {
    contact_pad_ = mr.contact_pad;
    if (contact_pad_ == 0.0 && n > 0)
      contact_pad_ = 0.02 * *std::min_element(r.begin(), r.end());
  }
  // Moving: not at rest and faster than rest_speed (a neighbour it can strike).
  auto moving = [&](std::size_t i) {
    return !(flags[i] & flag_at_rest) &&
           (!mr.resting || v[i].squaredNorm() >= mr.rest_speed * mr.rest_speed ||
            w[i].squaredNorm() * r[i] * r[i] >= mr.rest_speed * mr.rest_speed);
  };
  near_.assign(n, 0);
  struck_.assign(n, 0);
  double largest_reach = 0.0;
  if (neighbors_) {
    const auto offsets = neighbors_->offsets();
    const auto neighbors = neighbors_->neighbors();
    for (std::size_t i = 0; i < n; ++i) {
      const double speed_i = v[i].norm();
      const bool free_i = !(flags[i] & (flag_at_rest | flag_collision_step));
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = neighbors[k];
        const double reach = mr.approach_factor * (speed_i + v[j].norm()) * dt + contact_pad_;
        largest_reach = std::max(largest_reach, reach);
        const double gap = domain_.displacement(x[i], x[j]).norm() - r[i] - r[j];
        if (gap >= reach) continue;
        const bool free_j = !(flags[j] & (flag_at_rest | flag_collision_step));
        if (gap < 0.0 && (free_i || free_j) && step_ > 0) ++stats_.missed_contacts;
        near_[i] = near_[j] = 1;
        if (moving(i)) struck_[j] = 1;
        if (moving(j)) struck_[i] = 1;
      }
    }
  }
  if (!walls_.empty())
    for (std::size_t i = 0; i < n; ++i) {
      if (flags[i] & flag_at_rest) continue;
      const double reach = mr.approach_factor * v[i].norm() * dt + contact_pad_;
      for (const auto& wall : walls_) {
        const double gap = wall->proximity(x[i], domain_).distance - r[i];
        if (gap >= reach) continue;
        if (gap < 0.0 && !(flags[i] & flag_collision_step) && step_ > 0) ++stats_.missed_contacts;
        near_[i] = 1;
      }
    }
  if (neighbors_ && largest_reach > neighbors_->skin() && !reach_warned_) {
    fmt::print(stderr,
               "warning: Simulation multi_rate: the about-to-touch reach {:.3g} m exceeds the neighbour skin {:.3g} m; "
               "contacts may be missed (lower time_step or raise neighbor_skin)\n",
               largest_reach, neighbors_->skin());
    reach_warned_ = true;
  }
  // Wake the resting particles that must move, then pick the colliding ones.
  const auto id = particles_.id();
  auto rest = particles_.rest_state();
  const auto F = particles_.force();
  const auto M = particles_.torque();
  const bool torque = particles_.has(OptionalField::torque);
  const double fr2 = mr.rest_force * mr.rest_force;
  member_.assign(n, 0);
  members_.clear();
  joined_flag_.assign(n, 0);
  joined_.clear();
  stats_.free = stats_.resting = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (flags[i] & flag_at_rest) {
      const bool load_changed = (F[i] - rest[i].load_force).squaredNorm() > fr2 ||
                                (torque && (M[i] - rest[i].load_torque).squaredNorm() > fr2 * r[i] * r[i]);
      const bool check = mr.check_every > 0 && (step_ + id[i]) % std::uint64_t(mr.check_every) == 0;
      if (!struck_[i] && !load_changed && !check) {
        ++stats_.resting;
        flags[i] &= std::uint8_t(~flag_collision_step);
        continue;
      }
      stats_.woken_struck += struck_[i];
      stats_.woken_load += !struck_[i] && load_changed;
      stats_.woken_check += !struck_[i] && !load_changed;
      flags[i] &= std::uint8_t(~flag_at_rest);
      rest[i].calm_steps = 0;
      near_[i] = 1;  // it touches its deposit: sub-stepped
    }
    if (near_[i]) {
      if (!(flags[i] & flag_collision_step)) {  // joins the sub-stepped set: its contact force is new
        joined_flag_[i] = 1;
        joined_.push_back(static_cast<std::uint32_t>(i));
      }
      flags[i] |= flag_collision_step;
      member_[i] = 1;
      members_.push_back(static_cast<std::uint32_t>(i));
    } else {
      flags[i] &= std::uint8_t(~flag_collision_step);
      if (mr.resting) rest[i].calm_steps = 0;
      ++stats_.free;
    }
  }
  stats_.colliding = members_.size();
  member_version_ += 2;  // the joined set below takes the odd version
}

void Simulation::evaluate_joined_contacts(double t, std::uint64_t step) {
  // The particles that continue in the sub-stepped set keep the contact force of their last
  // sub-step (evaluated with the half-step velocities, as velocity Verlet has it); those that
  // join are evaluated now, without advancing the contact history.
  compute_fast_forces({joined_, joined_flag_, member_version_ + 1}, t, step, 0.0);
}

void Simulation::kick_free(double h) {
  const auto flags = particles_.flags();
  auto v = particles_.velocity();
  auto w = particles_.angular_velocity();
  const auto m = particles_.mass();
  const auto I = particles_.inertia();
  const auto F = particles_.force();
  const auto M = particles_.torque();
  const bool torque = particles_.has(OptionalField::torque);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (flags[i] & (flag_at_rest | flag_collision_step)) continue;
    v[i] += (h / m[i]) * F[i];
    if (torque) w[i] += (h / I[i]) * M[i];
  }
}

void Simulation::kick_colliding(double h) {
  auto v = particles_.velocity();
  auto w = particles_.angular_velocity();
  const auto m = particles_.mass();
  const auto I = particles_.inertia();
  const auto F = particles_.force();
  const auto M = particles_.torque();
  const auto Fc = particles_.collision_force();
  const auto Mc = particles_.collision_torque();
  const bool torque = particles_.has(OptionalField::torque);
  for (std::uint32_t i : members_) {
    v[i] += (h / m[i]) * (Fc[i] + F[i]);
    if (torque) w[i] += (h / I[i]) * (Mc[i] + M[i]);
  }
}

void Simulation::step_multi_rate() {
  const double dt = params_.time_step;
  if (step_ % 1000 == 0) check_time_step();
  if (!forces_current_) {
    update_neighbors();
    compute_slow_forces(time_, step_);
    classify();
    evaluate_joined_contacts(time_, step_);
    forces_current_ = true;
  }
  const CollisionSet set{members_, member_, member_version_};
  // The sub-step of this particle step: the fixed Δt_c, or what the colliding pairs' speeds need.
  int substeps = substeps_;
  if (params_.multi_rate.adaptive_collision_step && !members_.empty()) {
    ScopedTimer timer(timers_, timer_classify_);
    const StepContext context{domain_, neighbors_ ? &*neighbors_ : nullptr, walls_, time_, dt, step_, &set};
    double needed = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < effects_.size(); ++e)
      if (effects_[e].rate() == EffectRate::collision)
        if (auto h = effects_[e].collision_step(context, particles_)) needed = std::min(needed, *h);
    if (std::isfinite(needed))
      substeps = static_cast<int>(std::clamp(std::ceil(dt / needed - 1e-9), 1.0, double(substeps_)));
  }
  const double dc = dt / substeps;
  {
    // Free particles: the first half-kick under the slow forces and the drift of a whole Δt_p.
    ScopedTimer timer(timers_, timer_integrate_);
    kick_free(0.5 * dt);
    const auto flags = particles_.flags();
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (!(flags[i] & (flag_at_rest | flag_collision_step))) drift_one(particles_, domain_, i, dt);
  }
  // Colliding particles: velocity-Verlet sub-steps of Δt_c under contact + held slow forces.
  for (int s = 0; s < substeps; ++s) {
    {
      ScopedTimer timer(timers_, timer_integrate_);
      kick_colliding(0.5 * dc);
      for (std::uint32_t i : members_) drift_one(particles_, domain_, i, dc);
    }
    compute_fast_forces(set, time_ + (s + 1) * dc, step_ + 1, dc);
    ScopedTimer timer(timers_, timer_integrate_);
    kick_colliding(0.5 * dc);
  }
  stats_.collision_substeps += std::uint64_t(members_.size()) * std::uint64_t(substeps);
  if (!members_.empty()) {
    stats_.substeps += std::uint64_t(substeps);
    ++stats_.steps_with_collisions;
  }
  require_finite_state();
  rest_calm_particles();
  {
    std::optional<ScopedTimer> timer;
    if (inlet_) timer.emplace(timers_, timer_inlet_);
    outlet_.remove_escaped(particles_, domain_);
    if (inlet_ && step_ % std::uint64_t(inlet_every_) == 0) inlet_->inject(particles_, domain_, dt * inlet_every_);
  }
  update_neighbors();
  compute_slow_forces(time_ + dt, step_ + 1);
  {
    // Free particles (and the newly injected): the second half-kick under the new slow forces.
    ScopedTimer timer(timers_, timer_integrate_);
    kick_free(0.5 * dt);
  }
  time_ += dt;
  ++step_;
  classify();
  evaluate_joined_contacts(time_, step_);
}

}  // namespace clog
