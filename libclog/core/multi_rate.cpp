// Multi-rate particle stepping of Simulation (the rules: clog/core/multi_rate.hpp).

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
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

// members: their kicks and drifts are a few ns each, against ~1-2 us for a parallel region
constexpr std::size_t parallel_members = 1024;
// particles: classify's pass over their neighbour-list pairs (tens of ns per particle)
constexpr std::size_t parallel_classify = 1024;

}  // namespace

std::string describe(const MultiRateStats& m) {
  const double stepped = std::max(1.0, double(m.steps_with_collisions));
  return fmt::format("{:.3g} sub-steps ({:.3g} per particle step that had colliding particles; {:.3g} coarse ones, {} "
                     "steps in two levels), {:.3g} colliding particle sub-steps; at the end {} free, {} colliding, {} "
                     "at rest; came to rest {} times, woken {} times (struck {}, load {}, check {}); missed contacts {}",
                     double(m.substeps), double(m.substeps) / stepped, double(m.coarse_substeps) / stepped,
                     m.two_level_steps, double(m.collision_substeps), m.free, m.colliding, m.resting, m.rested,
                     m.woken_struck + m.woken_load + m.woken_check, m.woken_struck, m.woken_load, m.woken_check,
                     m.missed_contacts);
}

void Simulation::compute_slow_forces(double t, std::uint64_t step) {
  std::fill(particles_.force().begin(), particles_.force().end(), Vec3::Zero());
  if (particles_.has(OptionalField::torque))
    std::fill(particles_.torque().begin(), particles_.torque().end(), Vec3::Zero());
  const StepContext context{domain_, neighbors_ ? &*neighbors_ : nullptr, walls_, t, params_.time_step, step};
  effects_.add_forces(EffectRate::particle, context, particles_, {particles_.force(), particles_.torque()}, timers_);
}

void Simulation::compute_fast_forces(const CollisionSet& set, double t, std::uint64_t step, double dt) {
  compute_fast_forces(set, t, step, dt, {particles_.collision_force(), particles_.collision_torque()});
}

void Simulation::compute_fast_forces(const CollisionSet& set, double t, std::uint64_t step, double dt,
                                     ForceSink sink) {
  for (std::uint32_t i : set.receivers()) sink.force[i] = sink.torque[i] = Vec3::Zero();
  if (set.members.empty()) return;
  const StepContext context{domain_, neighbors_ ? &*neighbors_ : nullptr, walls_, t, dt, step, &set, wall_gap_};
  const bool torque = particles_.has(OptionalField::torque);
  effects_.add_forces(EffectRate::collision, context, particles_, {sink.force, torque ? sink.torque : std::span<Vec3>{}},
                      timers_);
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
  const double net_force = mr.rest_net_force > 0.0 ? mr.rest_net_force : mr.rest_force;
  const double vr2 = mr.rest_speed * mr.rest_speed, fr2 = net_force * net_force;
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
  // Per particle, once: its speed and whether it is moving (not at rest and faster than
  // rest_speed: a neighbour it can strike).
  speed_.resize(n);
  moving_.resize(n);
  const double vr2 = mr.rest_speed * mr.rest_speed;
  const int nthreads = std::min(thread_count(n, parallel_classify), 64);
  parallel_for(n, parallel_classify, [&](std::size_t i) {
    speed_[i] = v[i].norm();
    moving_[i] = !(flags[i] & flag_at_rest) &&
                 (!mr.resting || speed_[i] * speed_[i] >= vr2 || w[i].squaredNorm() * r[i] * r[i] >= vr2);
  });
  near_.assign(n, 0);
  struck_.assign(n, 0);
  wall_gap_.resize(walls_.empty() ? 0 : n);
  // The pairs in contiguous ranges of i per thread; a pair marks both its particles, so the marks
  // are relaxed atomic stores of 1 (plain stores on x86), the counts and the reach per thread.
  const auto mark = [](std::uint8_t& flag) { std::atomic_ref<std::uint8_t>(flag).store(1, std::memory_order_relaxed); };
  std::array<double, 64> reach_of{};
  std::array<std::uint64_t, 64> missed_of{};
  const auto offsets = neighbors_ ? neighbors_->offsets() : std::span<const std::uint32_t>{};
  const auto neighbors = neighbors_ ? neighbors_->neighbors() : std::span<const std::uint32_t>{};
  parallel_region(nthreads, [&](int t, int nt) {
    double largest = 0.0;
    std::uint64_t missed = 0;
    for (std::size_t i = n * t / nt, end = n * (t + 1) / nt; i < end; ++i) {
      if (neighbors_) {
        const bool free_i = !(flags[i] & (flag_at_rest | flag_collision_step));
        for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
          const std::uint32_t j = neighbors[k];
          const double reach = mr.approach_factor * (speed_[i] + speed_[j]) * dt + contact_pad_;
          largest = std::max(largest, reach);
          // gap = |d| − r_i − r_j < reach, compared squared (no root per pair)
          const double touch = r[i] + r[j], limit = touch + reach;
          const double distance2 = domain_.displacement(x[i], x[j]).squaredNorm();
          if (distance2 >= limit * limit) continue;
          const bool free_j = !(flags[j] & (flag_at_rest | flag_collision_step));
          if (distance2 < touch * touch && (free_i || free_j) && step_ > 0) ++missed;
          mark(near_[i]);
          mark(near_[j]);
          if (moving_[i]) mark(struck_[j]);
          if (moving_[j]) mark(struck_[i]);
        }
      }
      if (walls_.empty()) continue;
      // Every particle's least gap to the walls (a woken one joins the sub-steps below), for the
      // wall contacts' candidates and the sub-step plan (StepContext::wall_gaps).
      double least = std::numeric_limits<double>::infinity();
      const double reach = mr.approach_factor * speed_[i] * dt + contact_pad_;
      for (const auto& wall : walls_) {
        const double gap = wall->proximity(x[i], domain_).distance - r[i];
        least = std::min(least, gap);
        if (gap >= reach || (flags[i] & flag_at_rest)) continue;
        if (gap < 0.0 && !(flags[i] & flag_collision_step) && step_ > 0) ++missed;
        mark(near_[i]);
      }
      wall_gap_[i] = least;
    }
    reach_of[std::size_t(t)] = largest;
    missed_of[std::size_t(t)] = missed;
  });
  const double largest_reach = *std::max_element(reach_of.begin(), reach_of.end());
  for (std::uint64_t m : missed_of) stats_.missed_contacts += m;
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
  member_version_ += 3;  // the joined set below takes + 1, a two-level step's groups + 2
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
  kick_members(h, particles_.collision_force(), particles_.collision_torque(), true, members_);
}

void Simulation::drift_members(double h, std::span<const std::uint32_t> who) {
  parallel_for(who.size(), parallel_members, [&](std::size_t s) { drift_one(particles_, domain_, who[s], h); });
}

void Simulation::kick_members(double h, std::span<const Vec3> Fc, std::span<const Vec3> Mc, bool held,
                              std::span<const std::uint32_t> who) {
  auto v = particles_.velocity();
  auto w = particles_.angular_velocity();
  const auto m = particles_.mass();
  const auto I = particles_.inertia();
  const auto F = particles_.force();
  const auto M = particles_.torque();
  const bool torque = particles_.has(OptionalField::torque);
  parallel_for(who.size(), parallel_members, [&](std::size_t s) {
    const std::uint32_t i = who[s];
    v[i] += (h / m[i]) * (held ? Vec3(Fc[i] + F[i]) : Fc[i]);
    if (torque) w[i] += (h / I[i]) * (held ? Vec3(Mc[i] + M[i]) : Mc[i]);
  });
}

Simulation::SubstepPlan Simulation::plan_substeps(double dt) {
  SubstepPlan plan{substeps_, 1, 0};
  if (!params_.multi_rate.adaptive_collision_step || members_.empty()) return plan;
  ScopedTimer timer(timers_, timer_classify_);
  const CollisionSet set{members_, member_, member_version_};
  const StepContext context{domain_, neighbors_ ? &*neighbors_ : nullptr, walls_, time_, dt, step_, &set, wall_gap_};
  need_.resize(particles_.size());
  for (std::uint32_t i : members_) need_[i] = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < effects_.size(); ++e)
    if (effects_[e].rate() == EffectRate::collision) effects_[e].limit_collision_steps(context, particles_, need_);
  double shortest = std::numeric_limits<double>::infinity();
  for (std::uint32_t i : members_) shortest = std::min(shortest, need_[i]);
  if (!std::isfinite(shortest)) return plan;
  // One level: n_c sub-steps resolve the neediest member.
  const int one_level = static_cast<int>(std::clamp(std::ceil(dt / shortest - 1e-9), 1.0, double(substeps_)));
  plan.coarse = one_level;
  if (!params_.multi_rate.two_level_substeps || one_level < 2 || members_.size() < 2) return plan;
  // Two levels: n = 2, 4, 8, ... fine sub-steps per coarse one, m = ⌈n_c / n⌉ coarse ones; the
  // fine group is who needs less than H = Δt_p / m. Cost in pair evaluations (each pair is
  // shared by two members in the coarse pass, held by its fine member in the fine pass).
  const double members = double(members_.size());
  double best = double(one_level) * members;
  for (int n = 2; n <= one_level; n *= 2) {
    const int m = (one_level + n - 1) / n;
    const double coarse_step = dt / m;
    std::size_t fine = 0;
    for (std::uint32_t i : members_) fine += need_[i] < coarse_step;
    const double cost = m * members + 2.0 * m * n * double(fine);
    if (cost < best && fine < members_.size()) {
      best = cost;
      plan = {m, n, fine};
    }
  }
  return plan;
}

void Simulation::substep_one_level(double dt, int substeps, const CollisionSet& set) {
  const double dc = dt / substeps;
  // Velocity Verlet with the closing half-kick of each sub-step and the opening one of the next
  // fused into one kick (leapfrog): the forces see the same half-step velocities, one pass fewer.
  for (int s = 0; s < substeps; ++s) {
    {
      ScopedTimer timer(timers_, timer_integrate_);
      kick_colliding(s == 0 ? 0.5 * dc : dc);
      drift_members(dc, members_);
    }
    compute_fast_forces(set, time_ + (s + 1) * dc, step_ + 1, dc);
  }
  {
    ScopedTimer timer(timers_, timer_integrate_);
    kick_colliding(0.5 * dc);
  }
  stats_.collision_substeps += std::uint64_t(members_.size()) * std::uint64_t(substeps);
  stats_.substeps += std::uint64_t(substeps);
  stats_.coarse_substeps += std::uint64_t(substeps);
}

void Simulation::split_fine_zone() {
  in_fine_zone_.assign(particles_.size(), 0);
  for (std::uint32_t i : members_) in_fine_zone_[i] = fine_[i] || !neighbors_;
  if (neighbors_) {
    const auto offsets = neighbors_->offsets();
    const auto neighbors = neighbors_->neighbors();
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = neighbors[k];
        if (fine_[i] && member_[j]) in_fine_zone_[j] = 1;
        if (fine_[j] && member_[i]) in_fine_zone_[i] = 1;
      }
  }
  fine_zone_.clear();
  coarse_only_.clear();
  for (std::uint32_t i : members_) (in_fine_zone_[i] ? fine_zone_ : coarse_only_).push_back(i);
}

void Simulation::substep_two_levels(double dt, const SubstepPlan& plan) {
  const int m = plan.coarse, n = plan.fine_per_coarse;
  const double H = dt / m, h = H / n;
  const std::size_t count = particles_.size();
  fine_.assign(count, 0);
  for (std::uint32_t i : members_) fine_[i] = need_[i] < H;
  split_fine_zone();
  // The fine pairs move the fine zone only: the other members' velocities are constant between
  // the coarse half-kicks, so they drift H at once rather than n times h (the same to round-off).
  const CollisionSet fine{members_, member_, member_version_ + 2, fine_, PairGroup::fine, fine_zone_};
  const CollisionSet fine_all{members_, member_, member_version_ + 2, fine_, PairGroup::fine};
  const CollisionSet coarse{members_, member_, member_version_ + 2, fine_, PairGroup::coarse};
  // Zero-filled: Eigen leaves a new Vec3 uninitialised, and the effects' finiteness check reads
  // the whole sink, members or not (garbage there stopped a restarted run as "non-finite torque").
  coarse_force_.resize(count, Vec3::Zero());
  coarse_torque_.resize(count, Vec3::Zero());
  const ForceSink coarse_sink{coarse_force_, coarse_torque_};
  const auto Ff = particles_.collision_force();
  const auto Mf = particles_.collision_torque();
  // The contact forces at the step's start, split by group (dt = 0: no history advances); the
  // fine one over every member, so that those outside the fine zone hold a zero fine force.
  compute_fast_forces(fine_all, time_, step_, 0.0);
  compute_fast_forces(coarse, time_, step_, 0.0, coarse_sink);
  for (int c = 0; c < m; ++c) {
    {
      ScopedTimer timer(timers_, timer_integrate_);
      kick_members(0.5 * H, coarse_force_, coarse_torque_, true, members_);  // the coarse pairs and the held slow forces
    }
    for (int f = 0; f < n; ++f) {  // the fine half-kicks fused as in substep_one_level
      {
        ScopedTimer timer(timers_, timer_integrate_);
        kick_members(f == 0 ? 0.5 * h : h, Ff, Mf, false, fine_zone_);
        drift_members(h, fine_zone_);
      }
      compute_fast_forces(fine, time_ + (c * n + f + 1) * h, step_ + 1, h);
    }
    {
      ScopedTimer timer(timers_, timer_integrate_);
      kick_members(0.5 * h, Ff, Mf, false, fine_zone_);
      drift_members(H, coarse_only_);
    }
    compute_fast_forces(coarse, time_ + (c + 1) * H, step_ + 1, H, coarse_sink);
    ScopedTimer timer(timers_, timer_integrate_);
    kick_members(0.5 * H, coarse_force_, coarse_torque_, true, members_);
  }
  // The whole contact force, for the rest test and the next step's first half-kick.
  auto Fc = particles_.collision_force();
  auto Mc = particles_.collision_torque();
  for (std::uint32_t i : members_) {
    Fc[i] += coarse_force_[i];
    Mc[i] += coarse_torque_[i];
  }
  stats_.collision_substeps += std::uint64_t(members_.size()) * std::uint64_t(m) +
                               std::uint64_t(plan.fine_group) * std::uint64_t(m) * std::uint64_t(n);
  stats_.substeps += std::uint64_t(m) * std::uint64_t(n);
  stats_.coarse_substeps += std::uint64_t(m);
  ++stats_.two_level_steps;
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
  // The sub-steps of this particle step: the fixed Δt_c, or what the colliding pairs' speeds need.
  const SubstepPlan plan = plan_substeps(dt);
  {
    // Free particles: the first half-kick under the slow forces and the drift of a whole Δt_p.
    ScopedTimer timer(timers_, timer_integrate_);
    kick_free(0.5 * dt);
    const auto flags = particles_.flags();
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (!(flags[i] & (flag_at_rest | flag_collision_step))) drift_one(particles_, domain_, i, dt);
  }
  // Colliding particles: velocity-Verlet sub-steps under contact + held slow forces.
  if (!members_.empty()) {
    if (plan.fine_group > 0) substep_two_levels(dt, plan);
    else substep_one_level(dt, plan.coarse, set);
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
