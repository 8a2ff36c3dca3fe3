#pragma once
/// @file
/// A random dense packing of spheres in a periodic cube, for benchmarks: a "cake" of randomly
/// packed, touching spheres rather than a lattice.
///
/// Method (overlap relaxation, a Jacobi form of the soft-sphere energy minimisation used to make
/// jammed packings, e.g. O'Hern et al., Phys. Rev. E 68, 011306, 2003): N centres uniformly at
/// random, radii uniform in [r(1 − p), r(1 + p)], the box sized for the target volume fraction φ;
/// then, repeatedly, every overlapping pair pushes both spheres apart along their line of centres
/// by a share of the overlap. Above the jamming fraction (φ_J ≈ 0.64) the overlaps cannot all be
/// removed and the relaxation ends in a jammed random packing with small residual overlaps — a
/// cake under load. The neighbour search is libclog's own. The spheres are returned in cell order.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "clog/core/domain.hpp"
#include "clog/core/neighbor_list.hpp"
#include "clog/core/particle_store.hpp"
#include "clog/core/rng.hpp"

namespace clog::bench {

struct Packing {
  std::vector<Vec3> position;   ///< centres, m
  std::vector<double> radius;   ///< m
  double box = 0.0;             ///< edge of the periodic cube, m
  double mean_overlap = 0.0;    ///< mean overlap of touching pairs / mean diameter
  double contacts_per_particle = 0.0;  ///< touching pairs / N (coordination / 2)
  int iterations = 0;
};

/// A jammed random packing at volume fraction phi (use phi > 0.64 for a jammed cake).
inline Packing random_dense_packing(std::size_t n, double r, double polydispersity, double phi,
                                    std::uint64_t seed, int max_iterations = 400) {
  Rng rng(seed);
  Packing out;
  out.radius.resize(n);
  double volume = 0.0;
  for (auto& ri : out.radius) {
    ri = r * rng.uniform(1.0 - polydispersity, 1.0 + polydispersity);
    volume += 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
  }
  out.box = std::cbrt(volume / phi);
  const Domain domain(Vec3::Zero(), Vec3::Constant(out.box), {true, true, true});
  ParticleStore store;
  for (std::size_t i = 0; i < n; ++i) {
    NewParticle p;
    for (int a = 0; a < 3; ++a) p.position[a] = rng.uniform(0.0, out.box);
    p.radius = out.radius[i];
    p.density = 1.0;
    store.add(p);
  }
  NeighborList list(0.4 * r);
  std::vector<Vec3> shift(n);
  const double relaxation = 0.45;  // share of the overlap each sphere of a pair moves per sweep
  for (out.iterations = 0; out.iterations < max_iterations; ++out.iterations) {
    list.update(store, domain);
    auto x = store.position();
    const auto off = list.offsets();
    const auto nb = list.neighbors();
    std::fill(shift.begin(), shift.end(), Vec3::Zero());
    double overlap_sum = 0.0;
    std::size_t touching = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::uint32_t j = nb[k];
        const Vec3 d = domain.displacement(x[i], x[j]);
        const double dist = d.norm();
        const double overlap = out.radius[i] + out.radius[j] - dist;
        if (overlap <= 0.0 || dist == 0.0) continue;
        const Vec3 push = (relaxation * overlap / dist) * d;
        shift[i] += push;
        shift[j] -= push;
        overlap_sum += overlap;
        ++touching;
      }
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += shift[i];
      domain.wrap(x[i]);
    }
    out.mean_overlap = touching ? overlap_sum / double(touching) / (2.0 * r) : 0.0;
    out.contacts_per_particle = double(touching) / double(n);
  }
  // Hand the packing over in cell order, so that every code that reads it (libclog, LAMMPS from
  // the data file) starts spatially sorted, as LAMMPS's atom sorting and libclog's re-sorting
  // would make it anyway.
  list.build(store, domain);
  const std::vector<std::uint32_t> order(list.cell_order().begin(), list.cell_order().end());
  store.permute(order);
  out.position.assign(store.position().begin(), store.position().end());
  out.radius.assign(store.radius().begin(), store.radius().end());
  return out;
}

}  // namespace clog::bench
