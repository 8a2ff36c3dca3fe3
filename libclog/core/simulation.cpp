#include "clog/core/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "clog/core/error.hpp"
#include "clog/core/integrator.hpp"
#include "clog/core/serialization.hpp"

namespace clog {

namespace {
constexpr std::uint32_t state_version = 1;
}

Simulation::Simulation(const Domain& domain, const SimulationParams& params)
    : domain_(domain), params_(params) {
  require_non_negative("Simulation", "time_step", params.time_step);  // 0: choose_time_steps()
  require_non_negative("Simulation", "neighbor_skin", params.neighbor_skin);
  if (params.sort_every_builds < 0)
    throw_out_of_range("Simulation", "sort_every_builds", params.sort_every_builds, ">= 0");
  timer_integrate_ = timers_.add("integrate (velocity Verlet)");
  if (params.time_step > 0.0) set_time_steps(params.time_step, params.multi_rate.collision_step);
  const MultiRateParams& mr = params.multi_rate;
  if (!mr.enabled) return;
  if (!(mr.approach_factor >= 1.0) || !std::isfinite(mr.approach_factor))
    throw_out_of_range("Simulation multi_rate", "approach_factor", mr.approach_factor, ">= 1");
  require_non_negative("Simulation multi_rate", "contact_pad", mr.contact_pad);
  if (mr.resting) {
    require_positive("Simulation multi_rate", "rest_speed", mr.rest_speed);
    require_positive("Simulation multi_rate", "rest_force", mr.rest_force);
    require_non_negative("Simulation multi_rate", "rest_net_force", mr.rest_net_force);
    if (mr.rest_steps < 1) throw_out_of_range("Simulation multi_rate", "rest_steps", mr.rest_steps, ">= 1");
    if (mr.check_every < 0) throw_out_of_range("Simulation multi_rate", "check_every", mr.check_every, ">= 0");
  }
  particles_.enable(OptionalField::multi_rate);
  timer_classify_ = timers_.add("multi-rate: rest and reach");
}

void Simulation::set_time_steps(double time_step, double collision_step) {
  require_positive("Simulation", "time_step", time_step);
  params_.time_step = time_step;
  if (!params_.multi_rate.enabled) return;
  require_positive("Simulation multi_rate", "collision_step", collision_step);
  const double ratio = time_step / collision_step;
  if (!(ratio >= 1.0 - 1e-9) || std::abs(ratio - std::round(ratio)) > 1e-6 * ratio || ratio > 1e7)
    throw_out_of_range("Simulation multi_rate", "time_step / collision_step", ratio,
                       "a whole number in [1, 1e7] (the particle step is a whole number of collision steps)");
  params_.multi_rate.collision_step = collision_step;
  substeps_ = static_cast<int>(std::lround(ratio));
}

double Simulation::choose_time_steps(const NewParticle& typical, const TimeStepRules& rules) {
  if (step_ > 0) throw Error("Simulation::choose_time_steps: the run has begun; the steps are chosen before it");
  require_in_range("Simulation::choose_time_steps", "collision_fraction", rules.collision_fraction, 1e-6, 1.0);
  require_in_range("Simulation::choose_time_steps", "particle_fraction", rules.particle_fraction, 1e-6, 1.0);
  require_non_negative("Simulation::choose_time_steps", "travel", rules.travel);
  require_non_negative("Simulation::choose_time_steps", "speed", rules.speed);
  if (rules.substeps < 0) throw_out_of_range("Simulation::choose_time_steps", "substeps", rules.substeps, ">= 0");
  ParticleStore probe;  // one particle like the scene's, for the effects' stable steps
  probe.add(typical);
  const auto shortest = [&](auto keep) {
    double step = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < effects_.size(); ++e)
      if (keep(effects_[e]))
        if (auto h = effects_[e].stable_time_step(probe)) step = std::min(step, *h);
    return step;
  };
  const bool any_collision = effects_.has_rate(EffectRate::collision);
  const double resolved =
      shortest([&](const Effect& e) { return !any_collision || e.rate() == EffectRate::collision; });
  if (!std::isfinite(resolved))
    throw Error("Simulation::choose_time_steps: no registered effect has a stable time step; give "
                "SimulationParams::time_step instead");
  const double dt_c = rules.collision_fraction * resolved;
  if (!multi_rate()) {
    set_time_steps(dt_c, 0.0);
    return dt_c;
  }
  double limit = rules.particle_fraction * shortest([](const Effect& e) { return e.rate() == EffectRate::particle; });
  if (rules.travel > 0.0 && rules.speed > 0.0) limit = std::min(limit, rules.travel / rules.speed);
  const double n = rules.substeps > 0 ? double(rules.substeps)
                                      : std::isfinite(limit) ? std::clamp(std::floor(limit / dt_c), 1.0, 1e7) : 1.0;
  set_time_steps(n * dt_c, dt_c);
  return n * dt_c;
}

std::uint64_t Simulation::add_particle(const NewParticle& p) {
  static constexpr const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    require_finite("Simulation::add_particle", "position", p.position[a]);
    if (!domain_.periodic(a))
      require_in_range("Simulation::add_particle", fmt::format("position.{}", names[a]),
                       p.position[a], domain_.lo()[a], domain_.hi()[a]);
  }
  NewParticle wrapped = p;
  domain_.wrap(wrapped.position);
  forces_current_ = false;
  return particles_.add(wrapped);
}

const Wall& Simulation::add_wall(std::shared_ptr<const Wall> wall) {
  if (!wall) throw Error("Simulation::add_wall: null wall");
  wall->check_fits(domain_);
  walls_.push_back(std::move(wall));
  return *walls_.back();
}

Effect& Simulation::add_effect(std::unique_ptr<Effect> effect) {
  Effect& e = effects_.add(std::move(effect), particles_, domain_, timers_);
  if (e.needs_neighbors() && !neighbors_ && params_.neighbor_skin > 0.0) {
    neighbors_.emplace(params_.neighbor_skin);
    timer_neighbors_ = timers_.add("neighbour list");
  }
  forces_current_ = false;
  return e;
}

void Simulation::set_inlet(const InletParams& params, int every_steps) {
  if (every_steps < 1) throw_out_of_range("Simulation::set_inlet", "every_steps", every_steps, ">= 1");
  if (!inlet_) timer_inlet_ = timers_.add("inlet and outlet");
  inlet_.emplace(params, domain_);
  inlet_every_ = every_steps;
}

void Simulation::update_neighbors() {
  if (!effects_.needs_neighbors()) return;
  if (!neighbors_) {  // automatic skin: decided once, at the first build
    const double skin = 0.2 * particles_.max_radius();
    if (!(skin > 0.0))
      throw Error("Simulation: neighbor_skin = 0 (automatic) needs particles to size it; "
                  "set SimulationParams::neighbor_skin > 0");
    neighbors_.emplace(skin);
    timer_neighbors_ = timers_.add("neighbour list");
  }
  ScopedTimer timer(timers_, timer_neighbors_);
  if (!neighbors_->update(particles_, domain_)) return;
  if (params_.sort_every_builds > 0 && builds_since_sort_++ % params_.sort_every_builds == 0) {
    particles_.permute(neighbors_->cell_order());
    neighbors_->build(particles_, domain_);
  }
}

void Simulation::compute_forces(double t, std::uint64_t step) {
  const StepContext context{domain_, neighbors_ ? &*neighbors_ : nullptr, walls_, t,
                            params_.time_step, step};
  effects_.compute_forces(context, particles_, timers_);
  forces_current_ = true;
}

void Simulation::check_time_step() {
  if (params_.time_step_check == TimeStepCheck::off || time_step_warned_) return;
  for (std::size_t e = 0; e < effects_.size(); ++e) {
    const auto stable = effects_[e].stable_time_step(particles_);
    const bool collision = multi_rate() && effects_[e].rate() == EffectRate::collision;
    const double step = collision ? collision_step() : params_.time_step;
    if (!stable || step <= *stable) continue;
    const std::string message = fmt::format(
        "Simulation: {} = {:.4g} s exceeds the stable step {:.4g} s of effect '{}'",
        collision ? "collision_step" : "time_step", step, *stable, effects_[e].name());
    if (params_.time_step_check == TimeStepCheck::error) throw Error(message);
    fmt::print(stderr, "warning: {} (results may be inaccurate or unstable)\n", message);
    time_step_warned_ = true;
    return;
  }
}

void Simulation::require_finite_state() const {
  const auto x = particles_.position();
  const auto v = particles_.velocity();
  const auto flags = particles_.flags();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!x[i].allFinite() || !v[i].allFinite())
      throw Error(fmt::format("integrate: non-finite state of particle {} (id {}) at step {}{}", i, particles_.id()[i],
                              step_ + 1,
                              !multi_rate() ? "" : (flags[i] & flag_collision_step) ? " (colliding)" : " (free)"));
}

void Simulation::step() {
  if (!(params_.time_step > 0.0))
    throw Error("Simulation::step: no time step: give SimulationParams::time_step or call choose_time_steps()");
  if (multi_rate()) return step_multi_rate();
  const double dt = params_.time_step;
  if (step_ % 1000 == 0) check_time_step();
  if (!forces_current_) {
    update_neighbors();
    compute_forces(time_, step_);
  }
  {
    ScopedTimer timer(timers_, timer_integrate_);
    kick(particles_, 0.5 * dt);
    drift(particles_, domain_, dt);
    require_finite_state();
  }
  {
    std::optional<ScopedTimer> timer;
    if (inlet_) timer.emplace(timers_, timer_inlet_);
    outlet_.remove_escaped(particles_, domain_);
    if (inlet_ && step_ % std::uint64_t(inlet_every_) == 0)
      inlet_->inject(particles_, domain_, dt * inlet_every_);
  }
  update_neighbors();
  compute_forces(time_ + dt, step_ + 1);
  {
    ScopedTimer timer(timers_, timer_integrate_);
    kick(particles_, 0.5 * dt);
  }
  time_ += dt;
  ++step_;
}

void Simulation::run_until(double end_time, ProgressReporter* progress) {
  require_finite("Simulation::run_until", "end_time", end_time);
  if (progress) progress->update(time_, step_);
  // Compare against end − dt/2 so that round-off in time_ never adds a stray step.
  while (time_ < end_time - 0.5 * params_.time_step) {
    step();
    if (progress) progress->update(time_, step_);
  }
  if (progress && progress->enabled()) {
    progress->finish(time_, step_);
    timers_.print(progress->stream());  // the per-effect timing table closes the run's report
  }
}

void Simulation::save(BinaryWriter& out) const {
  out.write_tag("simulation");
  out.write(state_version);
  out.write(time_);
  out.write(step_);
  out.write(params_.time_step);
  out.write(forces_current_);
  out.write(builds_since_sort_);
  domain_.save(out);
  particles_.save(out);
  out.write(neighbors_.has_value());
  if (neighbors_) neighbors_->save(out);
  out.write(inlet_.has_value());
  if (inlet_) inlet_->save(out);
  outlet_.save(out);
  effects_.save(out);
}

void Simulation::load(BinaryReader& in) {
  in.expect_tag("simulation");
  const auto version = in.read<std::uint32_t>();
  if (version != state_version)
    throw_out_of_range("Simulation::load", "state version", version, fmt::format("{}", state_version));
  // Header values go to locals first: a checkpoint of another scene changes nothing.
  const auto time = in.read<double>();
  const auto step = in.read<std::uint64_t>();
  const auto dt = in.read<double>();
  const auto forces_current = in.read<bool>();
  const auto builds_since_sort = in.read<std::uint64_t>();
  if (dt != params_.time_step)
    throw_out_of_range("Simulation::load", "time_step", dt, fmt::format("{} (the scene's)", params_.time_step));
  domain_.check_matches(in);
  time_ = time;
  step_ = step;
  forces_current_ = forces_current;
  builds_since_sort_ = builds_since_sort;
  particles_.load(in);
  if (in.read<bool>()) {
    NeighborList restored = NeighborList::restore(in, particles_, domain_);
    if (params_.neighbor_skin > 0.0 && restored.skin() != params_.neighbor_skin)
      throw_out_of_range("Simulation::load", "neighbor_skin", restored.skin(),
                         fmt::format("{} (the scene's)", params_.neighbor_skin));
    if (!neighbors_) timer_neighbors_ = timers_.add("neighbour list");
    neighbors_.emplace(std::move(restored));
  }
  if (in.read<bool>() != inlet_.has_value())
    throw Error("Simulation::load: the checkpoint and the scene differ in having an inlet");
  if (inlet_) inlet_->load(in);
  outlet_.load(in);
  effects_.load(in, particles_);
  if (multi_rate()) {  // the sub-stepped set, as the flags record it (its forces are in the store)
    const auto flags = particles_.flags();
    member_.assign(flags.size(), 0);
    members_.clear();
    for (std::size_t i = 0; i < flags.size(); ++i)
      if (flags[i] & flag_collision_step) {
        member_[i] = 1;
        members_.push_back(static_cast<std::uint32_t>(i));
      }
    member_version_ += 3;
  }
}

}  // namespace clog
