#pragma once
/// @file
/// Reuse of the deposited cake's field: in the clogging scene most charges (the deposit) stay put
/// while a few (the free particles) move, so the static charges' own field is cached and kept up
/// to date as the cake changes, and only the interactions involving mobile charges are summed at
/// each evaluation.

#include <cstdint>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include "clog/core/serialization.hpp"
#include "clog/electrostatics/field_solver.hpp"

namespace clog::electrostatics {

class ImageSum;

/// E_i = E_i^{static sources} + E_i^{mobile sources} (superposition, the paper's Eq. 9), with the
/// boundaries of `static_solver`: open (DirectSum, FastMultipole) or a finite image sum (ImageSum,
/// images open or shell, in a periodic domain; the lattice sums are refused).
///
/// The static–static part (the field of the static charges at the static charges) comes from
/// `static_solver` when the cache is filled, and is then kept up to date charge by charge: a
/// static charge added, removed, or moved by more than `tolerance` from where the cache holds it
/// (or whose charge or radius changed) is an update — its old contribution subtracted from every
/// other static charge's field, its new one added, and its own field summed anew (3 N_static
/// pairs of the exact kernel per updated charge, against N_static² for a fill). A charge that
/// moved less than `tolerance` keeps its cached position: error ≈ tolerance·|∇E| (0: exact). The
/// cache is filled again when an evaluation would update a third of the static charges or more,
/// or once as many updates as static charges have accumulated since the last fill (which bounds
/// the round-off of the updates, and costs less than the updates it follows).
///
/// Each compute() adds the exact direct interactions mobile → all and static → mobile with the
/// vectorised P2P kernel of DirectSum (same overlap treatment, same images): cost O(N · N_mobile)
/// instead of the solver's O(N) with its large constant (or the image sum's N²). Which charges
/// are static is set by set_static() (e.g. the "deposited" state flag), with each charge's
/// persistent id so that the cache follows a charge whose index changes; without it all are
/// mobile and the result is the static solver's definition summed directly.
class StaticCakeField final : public FieldSolver {
 public:
  /// `static_solver` computes the static charges' own field at a fill; permittivity ε in F/m;
  /// tolerance in m (>= 0). Throws clog::Error for a periodic solver other than an ImageSum.
  StaticCakeField(std::unique_ptr<FieldSolver> static_solver, double permittivity, double tolerance = 0.0);
  ~StaticCakeField() override;
  std::string name() const override { return "static cake cache (" + static_solver_->name() + ")"; }
  FieldBoundaries boundaries() const override { return static_solver_->boundaries(); }
  /// One flag per charge (non-zero: static), in the order of the ChargeSet of compute(), and
  /// optionally one persistent id per charge (ParticleStore::id; distinct among the static ones),
  /// by which the cache recognises a charge from one evaluation to the next. Without ids the
  /// index is the identity: a reordering of the charges then shows as moved charges (correct,
  /// only costlier).
  void set_static(std::span<const std::uint8_t> is_static, std::span<const std::uint64_t> ids = {});
  void compute(const ChargeSet& charges, std::span<Vec3> field, std::span<double> potential) override;
  /// The cache (its charges, where it holds them, their field), so that a restarted run
  /// continues bit for bit; load() replaces the cache (the static flags are set anew by the
  /// next set_static()).
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);
  /// The solver of the static charges' own field, whose definition (boundaries, images) this is.
  const FieldSolver& static_solver() const { return *static_solver_; }
  /// Whether the last compute() refilled the cache from the static solver.
  bool refilled() const { return refilled_; }
  /// The static charges the last compute() updated in the cache (added, removed, moved beyond
  /// the tolerance); 0 when it refilled the cache or reused it unchanged.
  std::size_t updated() const { return updated_; }

 private:
  // The cache, one slot per static charge: its id, where it was summed, its charge and radius,
  // and the field (and potential) of the other static charges there, V/m and V.
  struct Cake {
    std::vector<std::uint64_t> id;
    std::vector<double> x, y, z, q, r, ex, ey, ez, phi;
    std::unordered_map<std::uint64_t, std::uint32_t> slot_of;
    std::size_t size() const { return id.size(); }
    void clear();
    void push(std::uint64_t id, const Vec3& x, double q, double r);
  };
  // What one static charge's update replaces: its slot and its former source (none when added).
  struct Change {
    std::uint32_t slot;
    bool had_old, removed;
    double x, y, z, q, r;
  };

  void fill(const ChargeSet& charges, bool with_potential);
  // Finds the static charges to update (changes_, slot_of_static_); false when a fill is due.
  bool find_changes(const ChargeSet& charges);
  void apply_changes();
  // Puts the cake's slots in the order of static_index_ (slot s: the s-th static charge).
  void reorder_cake();
  // targets += the field (and, with phi, the potential) of n sources at their images, without
  // 1/(4π ε); target t skips source t + self_offset (no_self: none).
  struct Targets {
    const double *x, *y, *z, *r;
    double *ex, *ey, *ez, *phi;
  };
  void add_field(const Targets& t, std::size_t nt, const double* const source[5], std::size_t n,
                 std::ptrdiff_t self_offset);

  std::unique_ptr<FieldSolver> static_solver_;
  double coulomb_constant_, tolerance_;
  // the images of the static solver: the minimum image along the periodic axes (ImageSum open),
  // or the sources replicated at every shift (ImageSum shell; {0} otherwise)
  const ImageSum* image_sum_ = nullptr;  // the static solver, when it is an image sum
  bool minimum_image_ = false;
  double period_[3] = {0, 0, 0};
  std::vector<Vec3> shifts_{Vec3::Zero()};
  bool refilled_ = false;
  std::size_t updated_ = 0, updates_since_fill_ = 0;
  bool cake_has_potential_ = false;
  std::vector<std::uint8_t> is_static_;
  std::vector<std::uint64_t> ids_;
  Cake cake_, spare_;  // spare_: reorder_cake's scratch, swapped with cake_ (its capacity reused)
  std::vector<std::uint32_t> static_index_, mobile_index_, slot_of_static_, order_;
  bool reorder_ = false;
  std::vector<std::uint8_t> seen_, changed_;
  std::vector<Change> changes_;
  std::vector<Vec3> fill_x_, fill_E_;
  std::vector<double> fill_phi_;
  std::vector<double> soa_, images_;  // structure-of-arrays scratch for the P2P kernel
};

}  // namespace clog::electrostatics
