#pragma once
/// @file
/// The deposit N_dep of the paper (Sec. III A): the particles held on the fibers, directly or
/// through the particles they rest on.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "clog/core/domain.hpp"
#include "clog/core/neighbor_list.hpp"
#include "clog/core/particle_store.hpp"
#include "clog/core/wall.hpp"

namespace clog::analysis {

/// Whether a sphere at x of radius r touches a wall: its centre within 1 % of r of the surface
/// (the one contact rule of the deposit and of example 08's drag budget).
bool touches_a_wall(std::span<const std::unique_ptr<Wall>> walls, const Domain& domain, const Vec3& x, double r);

/// Marks the deposit with flag_deposited and returns its size: the particles slower than
/// `speed_limit` that touch a wall, or touch (within 1 % of contact) a particle that is itself
/// deposited — the clusters of slow, touching particles (union–find over the neighbour list's
/// pairs) that touch a wall. Flags are recomputed at every call, so a particle swept off again
/// stops counting. `neighbors` must be current for `particles`.
class DepositFinder {
 public:
  std::size_t mark(ParticleStore& particles, const Domain& domain, const NeighborList& neighbors,
                   std::span<const std::unique_ptr<Wall>> walls, double speed_limit);

 private:
  std::vector<std::uint32_t> parent_;  // union–find forest, reused between calls
  std::vector<std::uint8_t> held_;
};

}  // namespace clog::analysis
