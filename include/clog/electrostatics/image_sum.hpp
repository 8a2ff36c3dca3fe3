#pragma once
/// @file
/// The direct pair sum in a periodic domain with a finite set of images: the domain's charges at
/// their nearest image (ImageTreatment::open) or the charges and their nearest image shell
/// (ImageTreatment::shell). Exact for its definition (no approximation, no accuracy knob).

#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "clog/core/units.hpp"
#include "clog/electrostatics/field_solver.hpp"
#include "clog/electrostatics/image_treatment.hpp"

namespace clog::electrostatics {

/// Parameters of an ImageSum.
struct ImageSumParams {
  ImageTreatment images = ImageTreatment::open;  ///< open or shell (all: SlabEwald, Ewald, PME)
  std::array<bool, 3> periodic{false, true, true};  ///< the domain's periodic axes
  Vec3 box_lo = Vec3::Zero();  ///< the domain's corners, m (periodic axes: the period box)
  Vec3 box_hi = Vec3::Zero();
  double permittivity = units::vacuum_permittivity;  ///< ε, F/m
};

/// E_i = Σ_j Σ_s q_j k(ρ) (r_ij − s) / (4π ε ρ³) over a finite set of images s of every charge,
/// with DirectSum's overlap rule (ρ = max(|r_ij − s|, r_i + r_j): a uniformly charged sphere of
/// radius r_i + r_j inside contact) and φ likewise.
///   open:  s is the minimum image of r_ij on the periodic axes (|r_ij − s|_a ≤ L_a/2), each charge
///          once; the sum the paper's open FMM evaluates, without the seam of the box.
///   shell: s = Σ_a n_a L_a ê_a, n_a ∈ {−1, 0, 1} on each periodic axis (3^p terms for p periodic
///          axes; 9 for y and z), the positions as stored (wrapped into the box; checked), the
///          charge's own images included and itself (s = 0) excluded.
/// Cost: N² (open) or 3^p N² (shell) pairs of the vectorised kernel shared with DirectSum
/// (≈ 2e9 pairs/s per core with AVX-512; shell at N = 2000 ≈ 20 ms), parallel over blocks of
/// targets (OpenMP), independent of the thread count. The field at the charges only; the same
/// definitions at arbitrary points: analysis::FrozenChargeField.
class ImageSum final : public FieldSolver {
 public:
  explicit ImageSum(const ImageSumParams& params);
  std::string name() const override;
  void compute(const ChargeSet& charges, std::span<Vec3> field, std::span<double> potential) override;
  FieldBoundaries boundaries() const override;
  const ImageSumParams& params() const { return params_; }
  /// The image shifts s of the shell treatment (the zero shift first); {0} for open.
  const std::vector<Vec3>& shifts() const { return shifts_; }
  /// Shell treatment: clog::Error, naming `who`, the charge and the coordinate, unless every
  /// position lies in the period box on the periodic axes (the shell's images are those of the
  /// stored positions); nothing for open.
  void require_in_period_box(std::string_view who, std::span<const Vec3> positions) const;

 private:
  ImageSumParams params_;
  double coulomb_constant_;
  std::vector<Vec3> shifts_;
  std::vector<double> soa_;  // sources (x, y, z, q, r) of every shift, then the targets' sums
};

}  // namespace clog::electrostatics
