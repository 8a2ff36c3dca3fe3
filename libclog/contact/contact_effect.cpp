#include "clog/contact/contact_effect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "clog/contact/dmt.hpp"
#include "clog/contact/jkr.hpp"
#include "clog/core/error.hpp"
#include "clog/core/neighbor_list.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/serialization.hpp"
#include "clog/core/wall.hpp"
#include "contact_batch.hpp"

namespace clog {
// ContactState is three plain vectors and a double: stored as its bytes in checkpoints.
template <>
inline constexpr bool is_bitwise_v<contact::ContactState> = true;
}  // namespace clog

namespace clog::contact {

namespace {
constexpr std::size_t parallel_threshold = 4096;       // particles
// list slots of a collision set: a sub-step's pair loop is ~20 ns per slot, so from a few hundred
// slots two threads gain (the clogging scene's sets of 500 … 5 000 slots; 4096 before, where its
// contact stage did not scale: 1.5× faster on two threads at t~ = 120 since)
constexpr std::size_t parallel_pair_threshold = 512;
constexpr double infinite = std::numeric_limits<double>::infinity();
constexpr std::uint64_t max_walls = 64;
}  // namespace

ContactEffect::ContactEffect(const ContactParams& params) : params_(params) {
  params.particles.validate("ContactEffect: particles");
  params.walls.validate("ContactEffect: walls");
  require_positive("ContactEffect", "max_impact_speed", params.max_impact_speed);
  if (!(params.safety_factor >= 1.0))
    throw_out_of_range("ContactEffect", "safety_factor", params.safety_factor, ">= 1");
  // Velocity Verlet is stable on a harmonic oscillation for ω Δt < 2, i.e. more than π steps per period.
  if (!(params.oscillation_steps >= 4.0))
    throw_out_of_range("ContactEffect", "oscillation_steps", params.oscillation_steps, ">= 4");
  params.laws.validate("ContactEffect: laws");
}

std::string ContactEffect::name() const {
  switch (params_.laws.normal) {
    case NormalModel::hertz: return "contact (Hertz)";
    case NormalModel::dmt: return "contact (DMT)";
    case NormalModel::jkr: break;
  }
  return "contact (JKR)";
}

namespace {

// The two time scales of one pair of bodies meeting at `speed`: the impact's (the Hertz duration
// and, with adhesion, the time to cross the adhesive range) and, with adhesion, the
// small-oscillation period of the contact at its zero-load point (infinite without adhesion).
// The Hertz duration is taken only where it is below `relevant` × the oscillation period (else
// left infinite): a caller that needs min(impact / S, oscillation / n) passes S / n and spares the
// fifth root of a settled pair, whose oscillation sets its sub-step (~6 % of the contact
// stage's time went to std::pow in the clogged pore).
struct PairTimes {
  double impact, oscillation;
};
PairTimes pair_times(const ContactConstants& c, NormalModel model, double speed, double relevant = infinite) {
  PairTimes t{infinite, infinite};
  double adhesive_range = infinite;  // the overlap range the impact must resolve at `speed`
  if (model == NormalModel::jkr && c.pull_off_force > 0.0) {
    // Stiffness of the JKR contact at equilibrium (â = 1): dF/dδ = 1.8 F_C / (6^{1/3} δ_C).
    const double k = 1.8 * c.pull_off_force / (cbrt6 * c.critical_overlap);
    t.oscillation = 2.0 * pi * std::sqrt(c.mass / k);
    // The neck's range δ_C must be resolved at the fastest speed: the force jumps by (8/9) F_C
    // at touch and by (5/9) F_C at break, and the step that straddles a jump errs by about
    // F·v·Δt in energy, against the work of separation ~0.46 F_C δ_C.
    adhesive_range = c.critical_overlap;
  } else if (model == NormalModel::dmt && c.pull_off_force > 0.0) {
    // DMT (dmt.hpp): zero load at δ_0, where Hertz's force equals F_C; stiffness there 2 E* √(R δ_0).
    const double delta_0 = dmt_equilibrium_overlap(c.pull_off_force, c.radius, c.modulus);
    t.oscillation = 2.0 * pi * std::sqrt(c.mass / dmt_contact_stiffness(delta_0, c.radius, c.modulus));
    // The force jumps by F_C at touch and at break; the adhesive well holds 0.6 F_C δ_0
    // (∫_0^{δ_0} (F_C − K δ^{3/2}) dδ), so δ_0 must be resolved at the fastest speed, as δ_C for JKR.
    adhesive_range = delta_0;
  }
  // Hertz impact duration (Johnson 1985, Eq. 11.24, with F = (4/3) E* √R δ^{3/2}):
  // 2.868 b^{1/5} with b = m*² / (R E*² v), below the bound B when b < (B / 2.868)⁵.
  const double b = c.mass * c.mass / (c.radius * c.modulus * c.modulus * speed);
  const double bound = relevant * t.oscillation / 2.868;
  if (!(bound < infinite) || b < bound * bound * bound * bound * bound) t.impact = 2.868 * std::pow(b, 0.2);
  t.impact = std::min(t.impact, adhesive_range / speed);
  return t;
}

// Collision time of one pair (ContactEffect::collision_time): the shortest of its time scales.
double pair_collision_time(const ContactConstants& c, NormalModel model, double speed) {
  const PairTimes t = pair_times(c, model, speed);
  return std::min(t.impact, t.oscillation);
}

}  // namespace

double ContactEffect::collision_time(double radius, double density) const {
  const double mass = 4.0 / 3.0 * pi * radius * radius * radius * density;
  double t = infinite;
  for (bool wall : {false, true}) {
    const PairProperties p = wall ? combine(params_.particles, radius, mass, params_.walls, infinite, infinite)
                                  : combine(params_.particles, radius, mass, params_.particles, radius, mass);
    t = std::min(t, pair_collision_time(contact_constants(p, params_.laws), params_.laws.normal,
                                        params_.max_impact_speed));
  }
  return t;
}

void ContactEffect::limit_collision_steps(const StepContext& context, const ParticleStore& particles,
                                          std::span<double> need) {
  const CollisionSet* set = context.collision_set;
  if (set == nullptr || set->members.empty() || context.neighbors == nullptr) return;
  const NeighborList& list = *context.neighbors;
  if (list.build_count() != list_build_ || particles.layout_version() != list_layout_) remap_history(particles, list);
  refresh_member_pairs(*set, list, particles);
  const auto x = particles.position();
  const auto v = particles.velocity();
  const auto w = particles.angular_velocity();
  const auto r = particles.radius();
  const auto m = particles.mass();
  const Material& mat = params_.particles;
  // Every pair that touches or may touch within the particle step limits the sub-step of its
  // members: its impact time (the Hertz duration, the time to cross the neck's range δ_C) over
  // safety_factor and its oscillation period over oscillation_steps, at the speed along its
  // normal: that speed alone drives the normal contact and its touch and break, while sliding,
  // rolling and spin at a steady overlap change neither (their springs are resolved by the
  // oscillation period). A pair not yet in contact takes its whole relative speed, which bounds
  // the normal one it may reach; a particle near a wall likewise. The speed is floored at 1e-3 of
  // max_impact_speed.
  const double floor_speed = 1e-3 * params_.max_impact_speed;
  const auto pair_step = [&](const ContactConstants& c, double speed) {
    const PairTimes t = pair_times(c, params_.laws.normal, std::max(speed, floor_speed),
                                   params_.safety_factor / params_.oscillation_steps);
    return std::min(t.impact / params_.safety_factor, t.oscillation / params_.oscillation_steps);
  };
  // Each pair's step in parallel (each list slot appears once: its constants are written by one
  // thread), then their minima per member in one serial pass.
  pair_step_.resize(member_pairs_.size());
  parallel_for(member_pairs_.size(), parallel_pair_threshold, [&](std::size_t q) {
    const auto [i, j, k] = member_pairs_[q];
    pair_step_[q] = infinite;
    const Vec3 d = context.domain.displacement(x[i], x[j]);
    const double distance = d.norm(), gap = distance - r[i] - r[j];
    const Vec3 dv = v[i] - v[j];
    const double reach_speed = dv.norm() + w[i].norm() * r[i] + w[j].norm() * r[j];
    if (!active_[k] && gap > 2.0 * reach_speed * context.dt + 0.02 * (r[i] + r[j])) return;
    if (!constants_ready_[k]) {
      pair_constants_[k] = contact_constants(combine(mat, r[i], m[i], mat, r[j], m[j]), params_.laws);
      constants_ready_[k] = 1;
    }
    const double speed = active_[k] && distance > 0.0 ? std::abs(dv.dot(d)) / distance : dv.norm();
    pair_step_[q] = pair_step(pair_constants_[k], speed);
  });
  for (std::size_t q = 0; q < member_pairs_.size(); ++q) {
    const auto [i, j, k] = member_pairs_[q];
    if (set->member[i]) need[i] = std::min(need[i], pair_step_[q]);
    if (set->member[j]) need[j] = std::min(need[j], pair_step_[q]);
  }
  // An impact's force reaches the particles in contact with the struck one within the impact:
  // each member takes the shortest need of the members it touches (one contact further), so
  // that under two-level sub-steps (multi_rate.hpp) the pairs around an impact are fine ones.
  for (const auto& [i, j, k] : member_pairs_) {
    if (!active_[k] || !set->member[i] || !set->member[j]) continue;
    spread_[k] = std::min(need[i], need[j]);
  }
  for (const auto& [i, j, k] : member_pairs_) {
    if (!active_[k] || !set->member[i] || !set->member[j]) continue;
    need[i] = std::min(need[i], spread_[k]);
    need[j] = std::min(need[j], spread_[k]);
  }
  if (context.walls.empty()) return;
  const auto id = particles.id();
  const bool gaps = context.wall_gaps.size() == particles.size();
  for (std::uint32_t i : set->members) {
    const double reach_speed = v[i].norm() + w[i].norm() * r[i];
    const double reach = 2.0 * reach_speed * context.dt + 0.02 * r[i];
    if (gaps && context.wall_gaps[i] > reach) continue;  // far from every wall
    for (std::size_t wi = 0; wi < context.walls.size(); ++wi) {
      const WallProximity p = context.walls[wi]->proximity(x[i], context.domain);
      if (p.distance - r[i] > reach) continue;
      const ContactConstants c =
          contact_constants(combine(mat, r[i], m[i], params_.walls, p.surface_radius, infinite), params_.laws);
      const bool touching = wall_state_.count(id[i] * max_walls + wi) > 0;
      const double speed = touching ? std::abs(v[i].dot(p.normal)) : v[i].norm();
      need[i] = std::min(need[i], pair_step(c, speed));
    }
  }
}

void ContactEffect::refresh_member_pairs(const CollisionSet& set, const NeighborList& list,
                                         const ParticleStore& particles) {
  if (set.version == member_version_ && list.build_count() == member_list_build_ &&
      particles.layout_version() == member_layout_)
    return;
  const auto offsets = list.offsets();
  const auto neighbors = list.neighbors();
  member_pairs_.clear();
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k)
      if (set.member[i] || set.member[neighbors[k]]) member_pairs_.push_back({std::uint32_t(i), neighbors[k], k});
  // Two-level sub-steps: the pairs with a fine member first, then the others.
  fine_pairs_ = member_pairs_.size();
  if (!set.fine.empty())
    fine_pairs_ = std::size_t(std::stable_partition(member_pairs_.begin(), member_pairs_.end(),
                                                    [&](const MemberPair& p) {
                                                      return set.fine[p.i] || set.fine[p.j];
                                                    }) -
                              member_pairs_.begin());
  member_version_ = set.version;
  member_list_build_ = list.build_count();
  member_layout_ = particles.layout_version();
}

std::optional<double> ContactEffect::stable_time_step(const ParticleStore& particles) const {
  if (particles.empty()) return std::nullopt;
  double step = infinite;
  const auto r = particles.radius();
  const auto m = particles.mass();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double density = m[i] / (4.0 / 3.0 * pi * r[i] * r[i] * r[i]);
    step = std::min(step, collision_time(r[i], density) / params_.safety_factor);
  }
  return step;
}

void ContactEffect::remap_history(const ParticleStore& particles, const NeighborList& list) {
  // Carry the active contacts of the old list over by the pair's ids.
  for (std::size_t k = 0; k < active_.size(); ++k)
    if (active_[k]) carried_.emplace(slot_ids_[k], pair_state_[k]);
  const auto id = particles.id();
  const auto offsets = list.offsets();
  const auto neighbors = list.neighbors();
  const std::size_t pairs = list.pair_count();
  slot_ids_.resize(pairs);
  pair_state_.assign(pairs, ContactState{});
  active_.assign(pairs, 0);
  pair_constants_.resize(pairs);
  spread_.resize(pairs);
  constants_ready_.assign(pairs, 0);
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint64_t a = id[i], b = id[neighbors[k]];
      slot_ids_[k] = {std::min(a, b), std::max(a, b)};
      if (carried_.empty()) continue;
      if (auto it = carried_.find(slot_ids_[k]); it != carried_.end()) {
        pair_state_[k] = it->second;
        active_[k] = 1;
      }
    }
  // Contacts not found in the new list have separated beyond the skin: they are over.
  carried_.clear();
  list_build_ = list.build_count();
  list_layout_ = particles.layout_version();
}

void ContactEffect::add_forces(const StepContext& context, const ParticleStore& particles,
                               ForceSink sink) {
  const NeighborList& list = *context.neighbors;
  if (list.build_count() != list_build_ || particles.layout_version() != list_layout_)
    remap_history(particles, list);
  if (context.walls.size() > max_walls)
    throw_out_of_range("ContactEffect", "number of walls", double(context.walls.size()), "<= 64");

  const std::size_t n = particles.size();
  const auto x = particles.position();
  const auto v = particles.velocity();
  const auto w = particles.angular_velocity();
  const auto r = particles.radius();
  const auto m = particles.mass();
  const auto offsets = list.offsets();
  const auto neighbors = list.neighbors();
  const double dt = context.dt;
  // dt = 0 (a multi-rate evaluation of the current state): the forces of the contacts as they
  // are, with no contact formed, broken or advanced (the history is left as it was).
  const bool advance = dt > 0.0;
  const Material& mat = params_.particles;
  const ContactLaws& laws = params_.laws;

  // One pair of the list (slot k, i < j in list order): added to the thread's batch when it touches
  // or holds a neck (true), else its contact, if any, ends (false).
  auto find_contact = [&](std::size_t i, std::uint32_t j, std::uint32_t k, ContactBatch& batch) {
    const Vec3 d = context.domain.displacement(x[i], x[j]);
    const double touch = r[i] + r[j], distance2 = d.squaredNorm();
    // The common case: apart and not attached.
    if (!active_[k] && distance2 > touch * touch) return false;
    // The pair's constants (R, m*, F_C, a_0, δ_C, ...) are derived once per list slot: the pair
    // and its radii do not change until the list is rebuilt.
    if (!constants_ready_[k]) {
      pair_constants_[k] = contact_constants(combine(mat, r[i], m[i], mat, r[j], m[j]), laws);
      constants_ready_[k] = 1;
    }
    // Decided on the squared distance: the square root and the normal are the batch's, four at a time.
    if (!in_contact_at(distance2, touch, active_[k] != 0, pair_constants_[k])) {
      if (advance) {
        active_[k] = 0;  // the neck broke: the contact and its history end
        pair_state_[k] = ContactState{};
      }
      return false;
    }
    if (advance) active_[k] = 1;
    batch.add({std::uint32_t(i), j, k}, d, touch);
    return true;
  };
  // Evaluates a thread's batch with the normal model `model` (std::integral_constant<NormalModel,
  // N>: chosen once, outside the pair loops, by with_normal_model below) and hands each pair's
  // force and torques to add(pair, force, torque_i, torque_j).
  const BatchInputs inputs{v, w, r, pair_constants_, pair_state_};
  auto evaluate = [&](auto model, ContactBatch& batch, auto&& add) {
    batch.evaluate<decltype(model)::value>(laws, inputs, dt, advance);
    batch.deliver(add);
    batch.clear();
  };

  const CollisionSet* set = context.collision_set;
  if (set != nullptr) {
    // Multi-rate sub-step: only the pairs with a sub-stepped member, listed once per change of the
    // members or of the list, in contiguous ranges per thread; forces reach the members only (the
    // others hold still).
    // Under two-level sub-steps the fine group's pairs come first in the list (refresh_member_pairs).
    refresh_member_pairs(*set, list, particles);
    const std::size_t first = set->pairs == PairGroup::coarse ? fine_pairs_ : 0;
    const std::size_t last = set->pairs == PairGroup::fine ? fine_pairs_ : member_pairs_.size();
    const std::size_t pairs = last - first;
    const int nthreads = thread_count(pairs, parallel_pair_threshold);
    // Thread 0 adds into the sink, every other thread into its own buffers, zeroed over the members
    // its share of the pairs can touch; after a barrier those are added into the sink thread after
    // thread, each thread's list split over the threads: the sink's entries are summed in the
    // order of a serial pass over the threads' buffers, at the cost of the members touched.
    const auto share = [&](int t) { return std::pair{first + pairs * t / nthreads, first + pairs * (t + 1) / nthreads}; };
    ThreadTargets& targets = thread_targets_[set->pairs == PairGroup::fine ? 1 : 0];
    if (nthreads > 1 && (targets.version != set->version || targets.list_build != list.build_count() ||
                         targets.layout != particles.layout_version() || targets.first != first ||
                         targets.last != last || targets.threads != nthreads)) {
      targets = {set->version, list.build_count(), particles.layout_version(), first, last, nthreads, {}};
      targets.of.resize(std::size_t(nthreads));
      target_stamp_.resize(n, 0);
      for (int t = 1; t < nthreads; ++t) {
        if (++stamp_ == 0) {  // the stamps wrapped: none may look current
          std::fill(target_stamp_.begin(), target_stamp_.end(), 0);
          stamp_ = 1;
        }
        const auto [begin, end] = share(t);
        for (std::size_t q = begin; q < end; ++q)
          for (std::uint32_t i : {member_pairs_[q].i, member_pairs_[q].j})
            if (set->member[i] && target_stamp_[i] != stamp_) {
              target_stamp_[i] = stamp_;
              targets.of[std::size_t(t)].push_back(i);
            }
      }
    }
    if (nthreads > 1) {
      thread_force_.resize(nthreads);
      thread_torque_.resize(nthreads);
    }
    thread_contacts_.assign(nthreads, 0);
    with_normal_model(laws.normal, [&](auto model) {
      parallel_region(nthreads, [&](int t, int) {
        Vec3* force = sink.force.data();
        Vec3* torque = sink.torque.data();
        if (t > 0) {
          thread_force_[t].resize(n);
          thread_torque_[t].resize(n);
          force = thread_force_[t].data();
          torque = thread_torque_[t].data();
          for (std::uint32_t i : targets.of[std::size_t(t)]) force[i] = torque[i] = Vec3::Zero();
        }
        ContactBatch batch;
        const auto add = [&](const ContactBatch::Pair& p, const Vec3& f, const Vec3& t_i, const Vec3& t_j) {
          if (set->member[p.i]) {
            force[p.i] += f;
            torque[p.i] += t_i;
          }
          if (set->member[p.j]) {
            force[p.j] -= f;
            torque[p.j] += t_j;
          }
        };
        std::size_t contacts = 0;
        const auto [begin, end] = share(t);
        for (std::size_t q = begin; q < end; ++q) {
          const auto [i, j, k] = member_pairs_[q];
          if (!find_contact(i, j, k, batch)) continue;
          ++contacts;
          if (batch.full()) evaluate(model, batch, add);
        }
        if (batch.size() > 0) evaluate(model, batch, add);
        thread_contacts_[t] = contacts;
        for (int source = 1; source < nthreads; ++source) {
#pragma omp barrier
          const std::vector<std::uint32_t>& of = targets.of[std::size_t(source)];
          const Vec3* tf = thread_force_[source].data();
          const Vec3* tt = thread_torque_[source].data();
          for (std::size_t s = of.size() * t / nthreads, stop = of.size() * (t + 1) / nthreads; s < stop; ++s) {
            sink.force[of[s]] += tf[of[s]];
            sink.torque[of[s]] += tt[of[s]];
          }
        }
      });
    });
  } else {
    // Every pair, in contiguous chunks of i per thread (the force arrays of neighbouring threads
    // overlap little); with one thread straight into the sink, otherwise each into its own zeroed
    // buffers, added into the sink after (Newton's third law holds pair by pair).
    const int nthreads = thread_count(n, parallel_threshold);
    if (nthreads > 1) {
      thread_force_.resize(nthreads);
      thread_torque_.resize(nthreads);
    }
    thread_contacts_.assign(nthreads, 0);
    with_normal_model(laws.normal, [&](auto model) {
      parallel_region(nthreads, [&](int t, int) {
        Vec3* force = sink.force.data();
        Vec3* torque = sink.torque.data();
        if (nthreads > 1) {
          thread_force_[t].assign(n, Vec3::Zero());
          thread_torque_[t].assign(n, Vec3::Zero());
          force = thread_force_[t].data();
          torque = thread_torque_[t].data();
        }
        std::size_t contacts = 0;
        ContactBatch batch;
        const auto add = [&](const ContactBatch::Pair& p, const Vec3& f, const Vec3& t_i, const Vec3& t_j) {
          force[p.i] += f;
          force[p.j] -= f;
          torque[p.i] += t_i;
          torque[p.j] += t_j;
        };
        for (std::size_t i = n * t / nthreads, end = n * (t + 1) / nthreads; i < end; ++i)
          for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
            if (!find_contact(i, neighbors[k], k, batch)) continue;
            ++contacts;
            if (batch.full()) evaluate(model, batch, add);
          }
        if (batch.size() > 0) evaluate(model, batch, add);
        thread_contacts_[t] = contacts;
      });
    });
    if (nthreads > 1)
      parallel_for(n, 0, [&](std::size_t i) {
        for (int t = 0; t < nthreads; ++t) {
          sink.force[i] += thread_force_[t][i];
          sink.torque[i] += thread_torque_[t][i];
        }
      });
  }
  pair_contacts_ = 0;
  for (std::size_t c : thread_contacts_) pair_contacts_ += c;

  // Particle–wall contacts (serial: few particles touch a wall at once). A contact is looked at
  // from 0.5 r away (below); in multi-rate sub-steps only the members within that band plus the
  // neighbour skin at the particle step's start are, found once per particle step (a particle
  // that moved a skin within one step would miss pair contacts too: Simulation warns when its
  // about-to-touch reach exceeds the skin; the 0.5 r band alone is 200 steps of travel at 4 U0
  // in the clogging scene).
  if (context.walls.empty()) return;
  const auto id = particles.id();
  std::span<const std::uint32_t> wall_members;
  if (set != nullptr && context.neighbors != nullptr) {
    if (context.step != wall_candidates_step_ || set->version != wall_candidates_version_ ||
        particles.layout_version() != wall_candidates_layout_) {
      wall_candidates_.clear();
      const double skin = context.neighbors->skin();
      const bool gaps = context.wall_gaps.size() == particles.size();  // found by the stepper: no wall asked
      for (std::uint32_t i : set->members) {
        if (gaps) {
          if (context.wall_gaps[i] <= 0.5 * r[i] + skin) wall_candidates_.push_back(i);
          continue;
        }
        for (const auto& wall : context.walls)
          if (wall->proximity(x[i], context.domain).distance - r[i] <= 0.5 * r[i] + skin) {
            wall_candidates_.push_back(i);
            break;
          }
      }
      wall_candidates_step_ = context.step;
      wall_candidates_version_ = set->version;
      wall_candidates_layout_ = particles.layout_version();
    }
    wall_members = wall_candidates_;
  } else if (set != nullptr) {
    wall_members = set->members;
  }
  const std::size_t wall_loop = set != nullptr ? wall_members.size() : n;
  const bool grouped = set != nullptr && set->pairs != PairGroup::all && !set->fine.empty();
  for (std::size_t s = 0; s < wall_loop; ++s) {
    const std::size_t i = set != nullptr ? wall_members[s] : s;
    if (grouped && (set->fine[i] != 0) != (set->pairs == PairGroup::fine)) continue;
    for (std::size_t wi = 0; wi < context.walls.size(); ++wi) {
      const WallProximity p = context.walls[wi]->proximity(x[i], context.domain);
      const double overlap = r[i] - p.distance;
      if (overlap < -0.5 * r[i]) continue;  // far from this wall (δ_C is a small fraction of r)
      const std::uint64_t key = id[i] * max_walls + wi;
      auto it = wall_state_.find(key);
      WallContact forming;  // dt = 0: a contact that would form now, evaluated but not recorded
      if (it == wall_state_.end()) {
        if (overlap < 0.0) continue;  // no contact forms before the surfaces touch
        if (advance) it = wall_state_.emplace(key, WallContact{}).first;
      }
      WallContact& contact = it != wall_state_.end() ? it->second : forming;
      if (!contact.constants_ready) {  // once per contact: the particle and the wall do not change
        contact.constants = contact_constants(
            combine(mat, r[i], m[i], params_.walls, p.surface_radius, infinite), laws);
        contact.constants_ready = true;
      }
      if (!in_contact(overlap, true, contact.constants)) {  // the neck broke
        if (advance) wall_state_.erase(it);
        continue;
      }
      const ContactKinematics kin{p.normal, overlap, v[i], w[i], Vec3::Zero(), r[i], 0.0};
      ContactState trial;  // dt = 0: the state's force only, as for the pairs
      const ContactResult res =
          evaluate_contact(contact.constants, laws, kin, advance ? contact.state : (trial = contact.state), dt);
      sink.force[i] += res.force;
      sink.torque[i] += res.torque_i;
    }
  }
}

void ContactEffect::save_state(BinaryWriter& out) const {
  out.write_tag("contact history");
  std::vector<PairKey> keys;
  std::vector<ContactState> states;
  for (std::size_t k = 0; k < active_.size(); ++k)
    if (active_[k]) {
      keys.push_back(slot_ids_[k]);
      states.push_back(pair_state_[k]);
    }
  out.write_array(std::span<const PairKey>(keys));
  out.write_array(std::span<const ContactState>(states));
  // Wall contacts in key order, so that the file does not depend on the hash map's layout.
  std::vector<std::pair<std::uint64_t, ContactState>> walls;
  for (const auto& [key, contact] : wall_state_) walls.emplace_back(key, contact.state);
  std::sort(walls.begin(), walls.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::uint64_t> wall_keys;
  std::vector<ContactState> wall_states;
  for (const auto& [key, state] : walls) {
    wall_keys.push_back(key);
    wall_states.push_back(state);
  }
  out.write_array(std::span<const std::uint64_t>(wall_keys));
  out.write_array(std::span<const ContactState>(wall_states));
}

void ContactEffect::load_state(BinaryReader& in) {
  in.expect_tag("contact history");
  std::vector<PairKey> keys;
  std::vector<ContactState> states;
  in.read_array(keys);
  in.read_array(states);
  if (keys.size() != states.size()) throw Error("ContactEffect::load_state: inconsistent history");
  // The list is remapped at the next evaluation: the carried contacts are found there by ids.
  active_.clear();
  carried_.clear();
  for (std::size_t k = 0; k < keys.size(); ++k) carried_.emplace(keys[k], states[k]);
  list_build_ = ~std::uint64_t{0};
  std::vector<std::uint64_t> wall_keys;
  std::vector<ContactState> wall_states;
  in.read_array(wall_keys);
  in.read_array(wall_states);
  if (wall_keys.size() != wall_states.size()) throw Error("ContactEffect::load_state: inconsistent wall history");
  wall_state_.clear();
  for (std::size_t k = 0; k < wall_keys.size(); ++k)
    wall_state_.emplace(wall_keys[k], WallContact{wall_states[k], {}, false});
}

}  // namespace clog::contact
