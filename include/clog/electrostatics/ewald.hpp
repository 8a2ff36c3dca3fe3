#pragma once
/// @file
/// Classic Ewald summation for a triply periodic box (Ewald 1921; in the form of Frenkel & Smit,
/// Understanding Molecular Simulation, Sec. 12.1), with the uniform neutralising background for
/// systems with net charge.

#include <array>
#include <cstdint>
#include <vector>

#include "clog/core/units.hpp"
#include "clog/electrostatics/field_solver.hpp"

namespace clog::electrostatics {

/// Parameters of an Ewald sum.
struct EwaldParams {
  Vec3 box = Vec3::Zero();       ///< edges of the periodic box, m (its lower corner is irrelevant)
  double permittivity = units::vacuum_permittivity;  ///< ε, F/m
  double accuracy = 1e-8;        ///< target relative error of the field; sets α, r_c and k_max
  double real_cutoff = 0.0;      ///< r_c, m; 0: half the shortest box edge
};

/// φ_i = k [ Σ_j Σ'_n q_j erfc(α r)/r + (4π/V) Σ_{k≠0} e^{−k²/4α²}/k² Re(S(k) e^{−i k·x_i})
///          − 2α q_i/√π − π Q/(V α²) ],   k = 1/(4π ε), S(k) = Σ_j q_j e^{i k·x_j}, Q = Σ q_j,
/// E_i = −∇φ_i (the real-space and reciprocal sums differentiated term by term).
/// The last term is the uniform background that neutralises a net charge Q; the boundary term is
/// "tin foil" (conducting surroundings), the usual choice for periodic systems. α and the cut-offs
/// follow from the accuracy ε with erfc(α r_c) ≈ ε and e^{−k_max²/4α²} ≈ ε (Kolafa & Perram 1992):
/// α = √(−ln ε)/r_c, k_max = 2α √(−ln ε). Cost O(N² (r_c/L)³ + N k_max³): the reference for
/// particle-mesh Ewald, not a method for large N. Coincident charges (r = 0) skip their real-space
/// interaction, as the direct sum without radii does, so results stay finite.
class Ewald final : public FieldSolver {
 public:
  explicit Ewald(const EwaldParams& params);
  std::string name() const override { return "ewald"; }
  void compute(const ChargeSet& charges, std::span<Vec3> field, std::span<double> potential) override;
  /// Periodic in x, y and z with the box edges (its lower corner is irrelevant).
  FieldBoundaries boundaries() const override { return {.periodic = {true, true, true}, .hi = params_.box}; }
  double splitting() const { return alpha_; }  ///< α, 1/m

  /// Building blocks shared with particle-mesh Ewald. real_space_sum writes the real-space sums
  /// Σ_j Σ'_n q_j erfc(αr)/r and its field (without the factor k), and removes the smooth part
  /// 2α q_j/√π of every pair at r = 0 (the self term, and coincident charges: see FieldSolver);
  /// finish adds the background to φ and multiplies both by k = 1/(4π ε).
  void real_space_sum(const ChargeSet& charges, std::span<Vec3> field, std::span<double> potential) const;
  void finish(const ChargeSet& charges, std::span<Vec3> field, std::span<double> potential) const;
  double real_cutoff() const { return r_cut_; }
  double reciprocal_cutoff() const { return k_max_; }  ///< 1/m

 private:
  EwaldParams params_;
  double alpha_, r_cut_, k_max_;
  // Cell-list scratch of real_space_sum (cell of each charge, charges by cell, cell starts, fill)
  // and the positions wrapped into the box.
  mutable std::array<std::vector<std::uint32_t>, 4> scratch_;
  mutable std::vector<Vec3> wrapped_;
};

}  // namespace clog::electrostatics
