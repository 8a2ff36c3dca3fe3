#include "clog/electrostatics/image_sum.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/units.hpp"
#include "p2p_kernel.hpp"

namespace clog::electrostatics {

ImageTreatment image_treatment_from_name(std::string_view name) {
  if (name == "open") return ImageTreatment::open;
  if (name == "shell") return ImageTreatment::shell;
  if (name == "all") return ImageTreatment::all;
  throw Error(fmt::format("image treatment '{}' is not one of open, shell, all", name));
}

ImageSum::ImageSum(const ImageSumParams& p)
    : params_(p), coulomb_constant_(1.0 / (4.0 * units::pi * p.permittivity)) {
  require_positive("ImageSum", "permittivity", p.permittivity);
  if (p.images == ImageTreatment::all)
    throw Error("ImageSum: images = all is the infinite lattice sum (SlabEwald, Ewald or "
                "ParticleMeshEwald), not a finite image sum (valid: open, shell)");
  const Vec3 L = p.box_hi - p.box_lo;
  for (int a = 0; a < 3; ++a)
    if (p.periodic[a] && !(L[a] > 0.0))
      throw Error(fmt::format("ImageSum: periodic axis {} has box_lo = {} and box_hi = {} (valid: "
                              "box_hi > box_lo)", a, p.box_lo[a], p.box_hi[a]));
  shifts_.push_back(Vec3::Zero());
  if (p.images == ImageTreatment::shell) {
    const int n[3] = {p.periodic[0] ? 1 : 0, p.periodic[1] ? 1 : 0, p.periodic[2] ? 1 : 0};
    for (int i = -n[0]; i <= n[0]; ++i)
      for (int j = -n[1]; j <= n[1]; ++j)
        for (int k = -n[2]; k <= n[2]; ++k)
          if (i || j || k) shifts_.emplace_back(i * L[0], j * L[1], k * L[2]);
  }
}

std::string ImageSum::name() const {
  return params_.images == ImageTreatment::open ? "image sum (open, minimum image)"
                                                : "image sum (nearest image shell)";
}

FieldBoundaries ImageSum::boundaries() const {
  FieldBoundaries b{.periodic = params_.periodic, .origin_matters = params_.images == ImageTreatment::shell};
  for (int a = 0; a < 3; ++a)
    if (params_.periodic[a]) b.lo[a] = params_.box_lo[a], b.hi[a] = params_.box_hi[a];
  return b;
}

void ImageSum::require_in_period_box(std::string_view who, std::span<const Vec3> positions) const {
  if (params_.images != ImageTreatment::shell) return;
  for (std::size_t i = 0; i < positions.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (params_.periodic[a] && !(positions[i][a] >= params_.box_lo[a] && positions[i][a] <= params_.box_hi[a]))
        throw Error(fmt::format("{} (shell): charge {} at {} = {} is outside the period box [{}, {}] (wrap the "
                                "positions into the domain)",
                                who, i, "xyz"[a], positions[i][a], params_.box_lo[a], params_.box_hi[a]));
}

void ImageSum::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_charge_set("ImageSum::compute", c, field, potential);
  const std::size_t n = c.position.size();
  const bool spheres = !c.radius.empty();
  const bool shell = params_.images == ImageTreatment::shell;
  require_in_period_box("ImageSum", c.position);
  const std::size_t ns = shifts_.size() * n;  // sources: every charge at every shift
  if (soa_.size() < 5 * ns + 4 * n) soa_.resize(5 * ns + 4 * n);
  double* x = soa_.data();
  double *y = x + ns, *z = y + ns, *q = z + ns, *r = q + ns, *ex = r + ns, *ey = ex + n, *ez = ey + n,
         *phi = ez + n;
  for (std::size_t s = 0; s < shifts_.size(); ++s)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = s * n + i;
      x[j] = c.position[i][0] + shifts_[s][0], y[j] = c.position[i][1] + shifts_[s][1];
      z[j] = c.position[i][2] + shifts_[s][2];
      q[j] = c.charge[i];
      r[j] = spheres ? c.radius[i] : 0.0;
    }
  std::fill(ex, ex + 4 * n, 0.0);
  const detail::SourceArrays sources{x, y, z, q, spheres ? r : nullptr};
  double period[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a)
    if (params_.periodic[a]) period[a] = params_.box_hi[a] - params_.box_lo[a];
  // Targets: the unshifted copy (the first n sources), in blocks of 32; each block writes only its
  // own sums. The target itself is the source with the same index (shift 0).
  constexpr std::size_t block = 32;
  const std::size_t blocks = (n + block - 1) / block;
  parallel_for(blocks, 2, [&](std::size_t b) {
    const std::size_t i0 = b * block, nt = std::min(block, n - i0);
    const detail::TargetArrays targets{x + i0, y + i0, z + i0, spheres ? r + i0 : nullptr,
                                       ex + i0, ey + i0, ez + i0, potential.empty() ? nullptr : phi + i0};
    if (shell) detail::p2p(targets, nt, sources, ns, std::ptrdiff_t(i0));
    else detail::p2p_minimum_image(targets, nt, sources, n, std::ptrdiff_t(i0), period);
  });
  const double k = coulomb_constant_;
  for (std::size_t i = 0; i < n; ++i) field[i] = k * Vec3(ex[i], ey[i], ez[i]);
  if (!potential.empty())
    for (std::size_t i = 0; i < n; ++i) potential[i] = k * phi[i];
}

}  // namespace clog::electrostatics
