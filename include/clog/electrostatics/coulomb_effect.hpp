#pragma once
/// @file
/// The Coulomb force on charged particles, F_i = q_i E(x_i) (the paper's Eq. 9), from any
/// FieldSolver, refreshed at its own period.

#include <memory>
#include <vector>

#include "clog/core/effect.hpp"
#include "clog/electrostatics/field_method.hpp"
#include "clog/electrostatics/field_solver.hpp"
#include "clog/electrostatics/static_cake_field.hpp"

namespace clog::electrostatics {

/// Effect "coulomb (<method>)": evaluates the field of all charges with the given solver and adds
/// q_i E_i to every particle. The charge field of the store is allocated when the effect is
/// registered; a scene without charges simply does not register it (and so has no solver and no
/// buffers). The solver's boundary conditions must be the domain's (checked when registered; the
/// image treatment, ImageTreatment, is the solver's choice). The long-range field changes slowly
/// next to contacts, so `refresh_period` k > 1 evaluates it every k-th step and reuses it in
/// between (the scheduler caches it); `refresh_displacement` d > 0 instead evaluates it when some
/// charge has moved more than d since the last evaluation (Effect::refresh_displacement).
class CoulombEffect final : public Effect {
 public:
  CoulombEffect(std::unique_ptr<FieldSolver> solver, int refresh_period = 1, double refresh_displacement = 0.0);
  /// The solver chosen by make_field_solver (method by name or "auto" from the periodicity and
  /// the expected number of charges; the paper's scene: Periodicity::yz). With
  /// `cache_deposited` (or any StaticCakeField given as the solver) the particles flagged
  /// `flag_deposited` are the static set at every evaluation.
  explicit CoulombEffect(const FieldMethodParams& method, int refresh_period = 1, double refresh_displacement = 0.0);

  /// "coulomb (<method>)": the sum it evaluates, the same with and without the cake cache (which
  /// changes the cost, not the definition; the name also tags the effect's checkpoint section).
  std::string name() const override { return "coulomb (" + (cake_ ? cake_->static_solver() : *solver_).name() + ")"; }
  FieldSet required_fields() const override { return OptionalField::charge; }
  int refresh_period() const override { return refresh_period_; }
  double refresh_displacement() const override { return refresh_displacement_; }
  /// Refuses (clog::Error) a solver whose boundaries() disagree with the domain: other periodic
  /// axes, other periods, another origin where it matters (the image shell), or an open-axis range
  /// (SlabEwald's x range) that does not hold the domain's.
  void bind(const ParticleStore& particles, const Domain& domain) override;
  void add_forces(const StepContext& context, const ParticleStore& particles, ForceSink sink) override;
  /// The cake cache's state, when there is one (checkpoint format 3; older files have none, and a
  /// file's cache is skipped by an effect without one).
  void save_state(BinaryWriter& out) const override;
  void load_state(BinaryReader& in) override;

  /// The field at every particle from the last evaluation, V/m.
  std::span<const Vec3> field() const { return field_; }

 private:
  std::unique_ptr<FieldSolver> solver_;
  int refresh_period_;
  double refresh_displacement_;
  std::vector<Vec3> field_;  // reused across steps
  StaticCakeField* cake_ = nullptr;       // the solver, when it caches the deposited cake
  std::vector<std::uint8_t> deposited_;  // static flags handed to it, reused
};

}  // namespace clog::electrostatics
