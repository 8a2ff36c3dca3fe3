#include "clog/core/effect_scheduler.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/serialization.hpp"

namespace clog {

namespace {

// Index of the first non-finite entry (of those `only` writes, when not null), or v.size().
std::size_t first_non_finite(std::span<const Vec3> v, const CollisionSet* only) {
  const std::size_t n = v.size();
  if (n == 0) return n;  // no such field (torque)
  bool bad = false;
  if (only == nullptr) {
    for (std::size_t i = 0; i < n; ++i) bad |= !std::isfinite(v[i][0] + v[i][1] + v[i][2]);
  } else {
    for (std::uint32_t i : only->receivers()) bad |= !std::isfinite(v[i][0] + v[i][1] + v[i][2]);
  }
  if (!bad) return n;  // the common case is one branch-free pass
  if (only != nullptr) {
    for (std::uint32_t i : only->receivers())
      if (!v[i].allFinite()) return i;
    return n;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!v[i].allFinite()) return i;
  return n;
}

}  // namespace

void check_finite(const ForceSink& sink, const ParticleStore& particles, const std::string& who,
                  const CollisionSet* members) {
  for (auto [field, values] : {std::pair{"force", sink.force}, std::pair{"torque", sink.torque}}) {
    const std::size_t i = first_non_finite(values, members);
    if (i < values.size())
      throw Error(fmt::format(
          "{}: non-finite {} ({}, {}, {}) on particle {} (id {}) at x = ({:.6g}, {:.6g}, {:.6g}) m",
          who, field, values[i][0], values[i][1], values[i][2], i, particles.id()[i],
          particles.position()[i][0], particles.position()[i][1], particles.position()[i][2]));
  }
}

Effect& EffectScheduler::add(std::unique_ptr<Effect> effect, ParticleStore& particles,
                             const Domain& domain, TimerTable& timers) {
  if (!effect) throw Error("EffectScheduler::add: null effect");
  const int period = effect->refresh_period();
  if (period < 1)
    throw_out_of_range(effect->name(), "refresh_period", period, "an integer >= 1");
  const double displacement = effect->refresh_displacement();
  if (!(displacement >= 0.0) || !std::isfinite(displacement))
    throw_out_of_range(effect->name(), "refresh_displacement", displacement, ">= 0 m (0: refresh by period)");
  particles.enable(effect->required_fields());
  effect->bind(particles, domain);
  const std::size_t timer = timers.add(effect->name());
  slots_.push_back({std::move(effect), timer, period, displacement, {}, {}, {}, ~std::uint64_t{0}});
  return *slots_.back().effect;
}

void EffectScheduler::compute_forces(const StepContext& context, ParticleStore& particles,
                                     TimerTable& timers) {
  std::fill(particles.force().begin(), particles.force().end(), Vec3::Zero());
  if (particles.has(OptionalField::torque))
    std::fill(particles.torque().begin(), particles.torque().end(), Vec3::Zero());
  for (auto& slot : slots_) add_slot(slot, context, particles, {particles.force(), particles.torque()}, timers);
}

void EffectScheduler::add_forces(EffectRate rate, const StepContext& context, const ParticleStore& particles,
                                 ForceSink sink, TimerTable& timers) {
  for (auto& slot : slots_)
    if (slot.effect->rate() == rate) add_slot(slot, context, particles, sink, timers);
}

bool EffectScheduler::has_rate(EffectRate rate) const {
  return std::any_of(slots_.begin(), slots_.end(), [&](const Slot& s) { return s.effect->rate() == rate; });
}

bool EffectScheduler::due(const Slot& slot, const StepContext& context, const ParticleStore& particles) {
  if (slot.cached_layout != particles.layout_version()) return true;
  if (slot.displacement == 0.0) return context.step % std::uint64_t(slot.period) == 0;
  const auto x = particles.position();
  const double d2 = slot.displacement * slot.displacement;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (context.domain.displacement(x[i], slot.cached_position[i]).squaredNorm() > d2) return true;
  return false;
}

void EffectScheduler::add_slot(Slot& slot, const StepContext& context, const ParticleStore& particles,
                               ForceSink sink, TimerTable& timers) {
  ScopedTimer timer(timers, slot.timer);
  const std::string& who = slot.effect->name();
  if (slot.period == 1 && slot.displacement == 0.0) {
    slot.effect->add_forces(context, particles, sink);
    check_finite(sink, particles, who, context.collision_set);
    return;
  }
  const std::size_t n = particles.size();
  const bool torque = !sink.torque.empty();
  if (due(slot, context, particles)) {
    slot.cached_force.assign(n, Vec3::Zero());
    slot.cached_torque.assign(torque ? n : 0, Vec3::Zero());
    ForceSink cache{slot.cached_force, slot.cached_torque};
    slot.effect->add_forces(context, particles, cache);
    check_finite(cache, particles, who);
    slot.cached_layout = particles.layout_version();
    if (slot.displacement > 0.0) slot.cached_position.assign(particles.position().begin(), particles.position().end());
  }
  for (std::size_t i = 0; i < n; ++i) sink.force[i] += slot.cached_force[i];
  if (torque)
    for (std::size_t i = 0; i < n; ++i) sink.torque[i] += slot.cached_torque[i];
}

bool EffectScheduler::needs_neighbors() const {
  return std::any_of(slots_.begin(), slots_.end(),
                     [](const Slot& s) { return s.effect->needs_neighbors(); });
}

std::optional<double> EffectScheduler::stable_time_step(const ParticleStore& particles) const {
  std::optional<double> dt;
  for (const auto& s : slots_)
    if (auto h = s.effect->stable_time_step(particles)) dt = dt ? std::min(*dt, *h) : *h;
  return dt;
}

void EffectScheduler::save(BinaryWriter& out) const {
  out.write_tag("effects");
  out.write<std::uint64_t>(slots_.size());
  for (const auto& s : slots_) {
    out.write_tag(s.effect->name());
    out.write_array(std::span<const Vec3>(s.cached_force));
    out.write_array(std::span<const Vec3>(s.cached_torque));
    // 0: no cache; 1: a cache; 2: a cache and, for refresh on motion, the positions it was
    // evaluated at (one byte, as the bool that checkpoints before refresh on motion held).
    const bool cached = s.cached_layout != ~std::uint64_t{0};
    const bool positions = cached && s.displacement > 0.0;
    out.write<std::uint8_t>(positions ? 2 : cached ? 1 : 0);
    if (positions) out.write_array(std::span<const Vec3>(s.cached_position));
    s.effect->save_state(out);
  }
}

void EffectScheduler::load(BinaryReader& in, const ParticleStore& particles) {
  in.expect_tag("effects");
  const auto n = in.read<std::uint64_t>();
  if (n != slots_.size())
    throw Error(fmt::format("EffectScheduler::load: the checkpoint holds {} effects, the scene {}",
                            n, slots_.size()));
  for (auto& s : slots_) {
    in.expect_tag(s.effect->name());
    in.read_array(s.cached_force);
    in.read_array(s.cached_torque);
    const auto cache = in.read<std::uint8_t>();
    if (cache > 2) throw Error(fmt::format("EffectScheduler::load: effect '{}': bad cache tag {}", s.effect->name(), cache));
    s.cached_position.clear();
    if (cache == 2) in.read_array(s.cached_position);
    // A cache without its positions (refreshed by period when written) is refreshed at the next step.
    const bool valid = cache == 1 ? s.displacement == 0.0 : cache == 2;
    if (cache == 2 && s.cached_position.size() != particles.size())
      throw Error(fmt::format("EffectScheduler::load: effect '{}' cached {} positions for {} particles",
                              s.effect->name(), s.cached_position.size(), particles.size()));
    s.cached_layout = valid ? particles.layout_version() : ~std::uint64_t{0};
    s.effect->load_state(in);
  }
}

}  // namespace clog
