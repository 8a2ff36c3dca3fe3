#pragma once
/// @file
/// The one interface of every electrostatic method: the Coulomb field and potential of a set of
/// point charges at the charges themselves (the paper's Eq. 9; SI units).

#include <array>
#include <span>
#include <string>
#include <string_view>

#include "clog/core/vec3.hpp"

namespace clog::electrostatics {

/// Charges and where to evaluate: the field E_i = Σ_{j≠i} q_j k(r_ij) r_ij / (4π ε r_ij³) and the
/// potential φ_i = Σ_{j≠i} q_j / (4π ε r_ij) at every charge. `radius` may be empty (point
/// charges) or give each charge's sphere radius, which sets the treatment of overlaps (see
/// DirectSum).
struct ChargeSet {
  std::span<const Vec3> position;  ///< m
  std::span<const double> charge;  ///< C
  std::span<const double> radius;  ///< m, empty or one per charge
};

/// The boundary conditions a solver was built for, so that a user (CoulombEffect) can check them
/// against the domain. Open solvers keep the default (no periodic axis, unbounded).
struct FieldBoundaries {
  std::array<bool, 3> periodic{false, false, false};
  /// Periodic axes: the period box [lo, hi). Open axes: the range the charges must stay in when
  /// the solver has one (lo < hi; SlabEwald's x range), unbounded when lo == hi.
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  /// Whether lo on the periodic axes is part of the definition (the image shell is built from the
  /// stored positions wrapped into [lo, hi)); otherwise only the periods L = hi − lo count.
  bool origin_matters = false;
};

/// The accuracy requests (relative field error) that every method accepts, one rule for all: from
/// 1e-12, a few hundred times double round-off in the sums, to 0.1. The exact direct sum accepts
/// and ignores them, so that a request valid for one method is valid for every method.
inline constexpr double min_accuracy = 1e-12, max_accuracy = 0.1;
/// Checks min_accuracy <= accuracy <= max_accuracy (clog::Error naming `where` otherwise).
void require_accuracy(std::string_view where, double accuracy);

/// Checks a ChargeSet and its output spans at a solver's boundary: matching sizes, finite
/// positions and charges, radii finite and >= 0 (clog::Error naming `where`, the charge index and
/// the coordinate). Every FieldSolver calls it first, so that a non-finite input never reaches a
/// cell index or a kernel.
void check_charge_set(std::string_view where, const ChargeSet& charges, std::span<const Vec3> field,
                      std::span<const double> potential);

/// A method computing the field and potential of a ChargeSet. Implementations: DirectSum (open
/// boundaries, exact; the reference), FastMultipole, Ewald, ParticleMeshEwald, SlabEwald (the
/// paper's mixed periodicity), ImageSum (finite image sets) and StaticCakeField; a distributed
/// solver can slot in through the same interface later.
///
/// Coincident charges, one treatment for every method: two point charges at exactly the same
/// position (and a charge and itself) do not act on each other, in the field or the potential;
/// each still acts on every other charge and, with periodic boundaries, on the other's images.
/// (With radii, DirectSum's overlap treatment applies instead: φ gets q_j/(r_i + r_j), E gets 0.)
/// tests/electrostatics/test_hard_cases.cpp checks that all methods agree on it.
class FieldSolver {
 public:
  virtual ~FieldSolver() = default;
  virtual std::string name() const = 0;
  /// Writes E (V/m) and φ (V) for every charge; `potential` may be empty.
  virtual void compute(const ChargeSet& charges, std::span<Vec3> field,
                       std::span<double> potential) = 0;
  /// Periodicity and box of the field computed (default: open boundaries).
  virtual FieldBoundaries boundaries() const { return {}; }
};

}  // namespace clog::electrostatics
