#pragma once
/// @file
/// The gas at particle positions from the staggered grid: each velocity component interpolated
/// trilinearly from its own faces, the gas fraction and the vorticity from cell centres (second
/// order, periodic-aware). This is the drag::GasSampler the drag effect reads (paper Eq. 5).

#include "clog/drag/gas_sampler.hpp"
#include "clog/fluid/gas_solver.hpp"

namespace clog::coupling {

class GridGasSampler final : public drag::GasSampler {
 public:
  /// `gas` must outlive the sampler. Call refresh() after every change of the gas velocity (a
  /// fluid step, a restored state).
  explicit GridGasSampler(const fluid::GasSolver& gas);

  /// Caches the cell-centred vorticity of the current gas velocity.
  void refresh();
  drag::GasSample sample_at(const Vec3& x) const override;
  /// Changes with the gas's own revision (its steps and gas fractions) and with every refresh().
  std::optional<std::uint64_t> revision() const override { return gas_.revision() + refreshes_; }

  /// Trilinear interpolation of a field whose nodes are the cell centres shifted by −h/2 along
  /// `shift_axis` (−1: cell centres); beyond the last node of a bounded axis the end value holds.
  double interpolate(std::span<const double> field, const fluid::Index3& nodes, int shift_axis,
                     const Vec3& x) const;

 private:
  /// The eight nodes around x and their trilinear weights, shared by every field on those nodes.
  struct Stencil {
    std::size_t index[8];
    double weight[8];
    double apply(std::span<const double> field) const;
  };
  Stencil stencil(const fluid::Index3& nodes, int shift_axis, const Vec3& x) const;

  const fluid::GasSolver& gas_;
  std::array<std::vector<double>, 3> vorticity_;  // per component, cell-centred
  std::vector<Vec3> cell_vorticity_;              // refresh() scratch
  std::uint64_t refreshes_ = 0;
};

}  // namespace clog::coupling
