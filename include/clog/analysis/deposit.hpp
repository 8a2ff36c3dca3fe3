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
bool touches_a_wall(std::span<const std::shared_ptr<const Wall>> walls, const Domain& domain, const Vec3& x, double r);

/// Marks the deposit with flag_deposited and returns its size: the clusters of touching (within
/// 1 % of contact) candidates that touch a wall (union–find over the neighbour list's pairs),
/// where a candidate is a particle slower than `speed_limit` or one deposited at the last call.
/// So a particle joins the deposit when it comes to rest on a wall or on the deposit, and stays
/// in it, at any speed, while it stays connected to a wall through touching deposited particles:
/// a cake that creeps or rattles under the flow keeps its count, and a particle swept off (out of
/// contact) stops counting. `neighbors` must be current for `particles`.
class DepositFinder {
 public:
  std::size_t mark(ParticleStore& particles, const Domain& domain, const NeighborList& neighbors,
                   std::span<const std::shared_ptr<const Wall>> walls, double speed_limit);

 private:
  std::vector<std::uint32_t> parent_;  // union–find forest, reused between calls
  std::vector<std::uint8_t> held_;
  std::vector<std::uint8_t> candidate_;
};

}  // namespace clog::analysis
