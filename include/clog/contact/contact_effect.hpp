#pragma once
/// @file
/// The contact effect: adhesive contact forces between all touching particles and between
/// particles and walls, with per-contact history that survives re-sorting and neighbour rebuilds.

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "clog/contact/contact_model.hpp"
#include "clog/contact/material.hpp"
#include "clog/core/effect.hpp"

namespace clog::contact {

/// Parameters of a ContactEffect.
struct ContactParams {
  Material particles;  ///< material of every particle
  Material walls;      ///< material of the walls (fibers)
  ContactLaws laws;    ///< one law per slot (contact_laws.hpp); checked by the constructor
  /// Fastest impact the scene can produce, m/s: sets the collision time and so the stable step.
  double max_impact_speed = 1.0;
  /// Stable step = collision time / safety_factor (20 resolves a Hertz impact to ~1% in e).
  double safety_factor = 20.0;
  /// Multi-rate adaptive sub-steps (limit_collision_steps): sub-steps per small-oscillation period
  /// of an adhesive contact (>= 4; velocity Verlet is stable above π). The impact's own time
  /// scales keep safety_factor; a settled contact, whose normal speed is small, is limited by this
  /// alone (benchmarks/README.md, "Collision sub-steps and the Coulomb refresh": its price).
  double oscillation_steps = 20.0;
};

/// Contact forces and torques (Effect "contact"). Pairs come from the neighbour list; each active
/// contact keeps its ContactState, stored alongside the list and carried over by the pair's ids
/// when the list is rebuilt or the store re-sorted. Wall contacts are keyed by (particle id, wall);
/// at most 64 walls.
class ContactEffect final : public Effect {
 public:
  explicit ContactEffect(const ContactParams& params);

  /// "contact (JKR)", "contact (Hertz)" or "contact (DMT)", after the normal model.
  std::string name() const override;
  FieldSet required_fields() const override { return OptionalField::torque; }
  bool needs_neighbors() const override { return true; }
  EffectRate rate() const override { return EffectRate::collision; }
  std::optional<double> stable_time_step(const ParticleStore& particles) const override;
  /// Multi-rate: each member's sub-step is at most that of each of its pairs (and wall contacts)
  /// that touch or may touch within the particle step: the impact time over safety_factor, the
  /// oscillation period over oscillation_steps (collision_time's terms); each at its own speed
  /// along the normal if in contact (sliding, rolling and spin at a steady overlap drive neither
  /// the normal contact nor its touch and break), at its whole relative speed if not yet; floored
  /// at 1e-3 max_impact_speed.
  void limit_collision_steps(const StepContext& context, const ParticleStore& particles,
                             std::span<double> need) override;
  void add_forces(const StepContext& context, const ParticleStore& particles, ForceSink sink) override;
  void save_state(BinaryWriter& out) const override;
  void load_state(BinaryReader& in) override;

  /// Number of particle–particle and particle–wall contacts after the last evaluation.
  std::size_t pair_contacts() const { return pair_contacts_; }
  std::size_t wall_contacts() const { return wall_state_.size(); }
  const ContactParams& params() const { return params_; }

  /// Collision time of the stiffest, fastest contact of particles of radius r and density ρ:
  /// the Hertz duration t_c = 2.868 (m*² / (R E*² v))^{1/5} (Johnson 1985, Eq. 11.24) at
  /// v = max_impact_speed and, with adhesion, the small-oscillation period 2π √(m*/k) at zero load
  /// (JKR: â = 1; DMT: δ_0, where Hertz's force equals F_C) and the time to cross the adhesive
  /// range at that speed (JKR: δ_C / v; DMT: δ_0 / v), whichever is shortest (the stable step is
  /// this divided by safety_factor).
  double collision_time(double radius, double density) const;

 private:
  struct PairKey {
    std::uint64_t lo, hi;
    bool operator==(const PairKey&) const = default;
  };
  struct PairKeyHash {
    std::size_t operator()(const PairKey& k) const {
      return std::size_t(k.lo * 0x9e3779b97f4a7c15ull ^ (k.hi + 0x632be59bd9b4e019ull + (k.lo << 6)));
    }
  };
  void remap_history(const ParticleStore& particles, const NeighborList& list);
  void refresh_member_pairs(const CollisionSet& set, const NeighborList& list, const ParticleStore& particles);

  ContactParams params_;
  // History aligned with the neighbour list's pair slots; active_[k] says whether slot k touches.
  std::vector<ContactState> pair_state_;
  std::vector<std::uint8_t> active_;
  std::vector<PairKey> slot_ids_;  // ids of the pair in each slot of the current list
  std::vector<ContactConstants> pair_constants_;  // per slot, derived when first needed
  std::vector<std::uint8_t> constants_ready_;
  std::uint64_t list_build_ = ~std::uint64_t{0};
  std::uint64_t list_layout_ = ~std::uint64_t{0};
  std::unordered_map<PairKey, ContactState, PairKeyHash> carried_;  // remap scratch / restart
  struct WallContact {
    ContactState state;
    ContactConstants constants;  // derived at the first evaluation of the contact
    bool constants_ready = false;
  };
  std::unordered_map<std::uint64_t, WallContact> wall_state_;  // key: id × 64 + wall index
  std::size_t pair_contacts_ = 0;
  // Per-thread force and torque buffers for Newton's third law under OpenMP (allocated once).
  std::vector<std::vector<Vec3>> thread_force_, thread_torque_;
  std::vector<std::size_t> thread_contacts_;
  // Multi-rate sub-steps: the members that each thread but the first can touch in its share of
  // the member pairs, listed once per change of the pairs or their split (one cache per pair
  // group: two-level sub-steps alternate the fine and the coarse pairs), so that its buffers are
  // zeroed and added into the sink over those alone.
  struct ThreadTargets {
    std::uint64_t version = ~std::uint64_t{0}, list_build = 0, layout = 0;
    std::size_t first = 0, last = 0;
    int threads = 0;
    std::vector<std::vector<std::uint32_t>> of;  // per thread (the first's empty)
  };
  std::array<ThreadTargets, 2> thread_targets_;  // [1]: the fine group's pairs
  std::vector<std::uint32_t> target_stamp_;
  std::uint32_t stamp_ = 0;
  // Multi-rate sub-steps: the list slots (i, k) with a sub-stepped member, and what they were built for.
  struct MemberPair {
    std::uint32_t i, j, k;  // j = the list's neighbors[k], kept here: one dependent load fewer per visit
  };
  std::vector<MemberPair> member_pairs_;
  std::size_t fine_pairs_ = 0;  // two-level sub-steps: member_pairs_[0, fine_pairs_) have a fine member
  std::vector<double> spread_;  // limit_collision_steps: per slot, the shorter need of the pair's members
  std::vector<double> pair_step_;  // limit_collision_steps: per member pair, the sub-step it needs
  std::uint64_t member_version_ = ~std::uint64_t{0}, member_list_build_ = ~std::uint64_t{0},
                member_layout_ = ~std::uint64_t{0};
  // Multi-rate sub-steps: the members near enough a wall to touch it within the particle step
  // (found once per particle step, not at every sub-step), and what they were found for.
  std::vector<std::uint32_t> wall_candidates_;
  std::uint64_t wall_candidates_step_ = ~std::uint64_t{0}, wall_candidates_version_ = ~std::uint64_t{0},
                wall_candidates_layout_ = ~std::uint64_t{0};
};

}  // namespace clog::contact
