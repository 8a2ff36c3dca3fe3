#pragma once
/// @file
/// The particle store: one array per field (structure of arrays), stable ids, optional fields.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "clog/core/vec3.hpp"

namespace clog {

class BinaryWriter;
class BinaryReader;

/// State flags of a particle; several may be set at once (a deposited particle is also in contact).
enum ParticleFlag : std::uint8_t {
  flag_free = 0,            ///< no flag set: moving freely
  flag_in_contact = 1u << 0,  ///< touching another particle or a wall
  flag_deposited = 1u << 1,   ///< captured (held on a fiber or on the cake)
  flag_left_domain = 1u << 2, ///< crossed an open face; removed at the end of the step
  /// Multi-rate stepping (clog/core/multi_rate.hpp): at rest in a deposit, not integrated until woken.
  flag_at_rest = 1u << 3,
  /// Multi-rate stepping: sub-stepped at the collision step Δt_c in the current particle step.
  flag_collision_step = 1u << 4,
};

/// Fields that are allocated only when an effect asks for them (DESIGN.md "Particle store").
enum class OptionalField : std::uint8_t {
  charge = 1u << 0,       ///< electric charge q, C
  torque = 1u << 1,       ///< torque accumulator, N·m (needed by any effect that spins particles)
  orientation = 1u << 2,  ///< unit quaternion, integrated from the angular velocity
  /// Multi-rate stepping (clog/core/multi_rate.hpp): the contact force and torque of the last
  /// collision sub-step, and the RestState.
  multi_rate = 1u << 3,
};

/// A set of OptionalField values.
class FieldSet {
 public:
  constexpr FieldSet() = default;
  constexpr FieldSet(OptionalField f) : bits_(static_cast<std::uint8_t>(f)) {}  // NOLINT: implicit
  constexpr FieldSet operator|(FieldSet o) const { return FieldSet(std::uint8_t(bits_ | o.bits_)); }
  constexpr bool contains(OptionalField f) const { return bits_ & static_cast<std::uint8_t>(f); }
  constexpr std::uint8_t bits() const { return bits_; }

 private:
  constexpr explicit FieldSet(std::uint8_t b) : bits_(b) {}
  std::uint8_t bits_ = 0;
};
constexpr FieldSet operator|(OptionalField a, OptionalField b) { return FieldSet(a) | b; }

/// What multi-rate stepping keeps per particle (clog/core/multi_rate.hpp): how many particle steps
/// in a row it has been calm, and the slow load (force, torque) it carried when it came to rest,
/// against which a change of load is measured.
struct RestState {
  Vec3 load_force = Vec3::Zero();   ///< N
  Vec3 load_torque = Vec3::Zero();  ///< N·m
  std::uint32_t calm_steps = 0;
  std::uint32_t reserved = 0;
};

/// Everything needed to create one spherical particle (SI units).
struct NewParticle {
  Vec3 position = Vec3::Zero();          ///< centre, m
  Vec3 velocity = Vec3::Zero();          ///< m/s
  Vec3 angular_velocity = Vec3::Zero();  ///< rad/s
  double radius = 0.0;                   ///< m, > 0
  double density = 0.0;                  ///< kg/m³, > 0
  double charge = 0.0;                   ///< C; a non-zero charge enables the charge field
};

/// Structure-of-arrays store of spherical particles.
///
/// Index i addresses particle i in every array; indices change when particles are removed or
/// re-sorted, the id never does (history and output key on ids). Mass and moment of inertia follow
/// from radius and density: m = 4/3 π r³ ρ, I = 2/5 m r² (solid sphere).
///
/// Forward compatibility with domain decomposition: particles [0, size()) are owned; ghost copies
/// from neighbouring subdomains will be appended after them, so loops that update state run over
/// size() and never over the arrays' capacity.
class ParticleStore {
 public:
  /// Number of owned particles.
  std::size_t size() const { return id_.size(); }
  bool empty() const { return id_.empty(); }

  /// Adds a particle after validating it (clog::Error on a non-positive radius or density or a
  /// non-finite vector); returns its stable id.
  std::uint64_t add(const NewParticle& p);

  /// Removes particle i; the last particle takes its index.
  void remove(std::size_t i);
  /// Removes every particle whose flags contain `flag`; keeps the order of the others.
  std::size_t remove_flagged(std::uint8_t flag);
  /// Reorders every array so that new index k holds old particle order[k] (a permutation).
  void permute(std::span<const std::uint32_t> order);

  /// Allocates optional fields (idempotent; existing particles get zero charge/torque and the
  /// identity orientation).
  void enable(FieldSet fields);
  bool has(OptionalField f) const { return enabled_.contains(f); }
  FieldSet enabled_fields() const { return enabled_; }

  /// Counter bumped by every add/remove/permute; lets caches (neighbour lists, force caches) see
  /// that indices changed.
  std::uint64_t layout_version() const { return layout_version_; }
  /// The id the next added particle receives.
  std::uint64_t next_id() const { return next_id_; }

  // --- fields; spans over [0, size()) ---
  std::span<Vec3> position() { return position_; }
  std::span<const Vec3> position() const { return position_; }
  std::span<Vec3> velocity() { return velocity_; }
  std::span<const Vec3> velocity() const { return velocity_; }
  std::span<Vec3> angular_velocity() { return angular_velocity_; }
  std::span<const Vec3> angular_velocity() const { return angular_velocity_; }
  std::span<Vec3> force() { return force_; }  ///< N, accumulated by the effects
  std::span<const Vec3> force() const { return force_; }
  std::span<Vec3> torque() { return torque_; }  ///< N·m; empty unless enabled
  std::span<const Vec3> torque() const { return torque_; }
  std::span<const double> radius() const { return radius_; }          ///< m
  std::span<const double> mass() const { return mass_; }              ///< kg
  std::span<const double> inertia() const { return inertia_; }        ///< kg·m²
  std::span<double> charge() { return charge_; }                      ///< C; empty unless enabled
  std::span<const double> charge() const { return charge_; }
  std::span<Eigen::Quaterniond> orientation() { return orientation_; }  ///< empty unless enabled
  std::span<const Eigen::Quaterniond> orientation() const { return orientation_; }
  std::span<Vec3> collision_force() { return collision_force_; }    ///< N; empty unless multi_rate
  std::span<const Vec3> collision_force() const { return collision_force_; }
  std::span<Vec3> collision_torque() { return collision_torque_; }  ///< N·m; empty unless multi_rate
  std::span<const Vec3> collision_torque() const { return collision_torque_; }
  std::span<RestState> rest_state() { return rest_state_; }        ///< empty unless multi_rate
  std::span<const RestState> rest_state() const { return rest_state_; }
  std::span<const std::uint64_t> id() const { return id_; }
  std::span<std::uint8_t> flags() { return flags_; }
  std::span<const std::uint8_t> flags() const { return flags_; }

  /// Largest radius currently stored (0 when empty).
  double max_radius() const;

  /// Serialises every array (checkpoints).
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  template <class Self, class F>
  static void for_each_array(Self& self, F&& f);

  std::vector<Vec3> position_, velocity_, angular_velocity_, force_, torque_;
  std::vector<double> radius_, mass_, inertia_, charge_;
  std::vector<Eigen::Quaterniond> orientation_;
  std::vector<Vec3> collision_force_, collision_torque_;
  std::vector<RestState> rest_state_;
  std::vector<std::uint64_t> id_;
  std::vector<std::uint8_t> flags_;
  std::vector<std::uint32_t> kept_;  // scratch of remove_flagged
  /// Scratch of permute, in blocks aligned for any field: an Eigen quaternion is 32-byte aligned
  /// in an AVX build and copied with aligned loads, which a std::byte buffer does not guarantee.
  struct alignas(64) ScratchBlock {
    std::byte bytes[64];
  };
  std::vector<ScratchBlock> scratch_;
  FieldSet enabled_;
  std::uint64_t next_id_ = 0;
  std::uint64_t layout_version_ = 0;
};

}  // namespace clog
