#include "clog/analysis/deposit.hpp"

#include "clog/core/error.hpp"

namespace clog::analysis {

bool touches_a_wall(std::span<const std::shared_ptr<const Wall>> walls, const Domain& domain, const Vec3& x, double r) {
  for (const auto& wall : walls)
    if (wall->proximity(x, domain).distance <= 1.01 * r) return true;
  return false;
}

std::size_t DepositFinder::mark(ParticleStore& p, const Domain& domain, const NeighborList& list,
                                std::span<const std::shared_ptr<const Wall>> walls, double speed_limit) {
  require_positive("DepositFinder::mark", "speed_limit", speed_limit);
  const std::size_t n = p.size();
  if (n == 0) return 0;
  if (list.offsets().size() != n + 1)
    throw Error("DepositFinder::mark: the neighbour list is not that of the particles (rebuild it first)");
  auto flags = p.flags();
  const auto x = p.position();
  const auto v = p.velocity();
  const auto r = p.radius();
  // A candidate is slow, or was deposited at the last call: a deposit that creeps or rattles
  // under the flow (at k/k0 ≈ 0.05 its particles move faster than 1 % of U0 for long stretches)
  // stays a deposit while it stays connected to a wall.
  const double slow2 = speed_limit * speed_limit;
  candidate_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    candidate_[i] = v[i].squaredNorm() <= slow2 || (flags[i] & flag_deposited) != 0;
  parent_.resize(n);
  for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  auto root = [&](std::uint32_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i) {  // each pair once, from the half list
    if (!candidate_[i]) continue;
    for (std::uint32_t j : list.neighbors_of(i)) {
      if (!candidate_[j]) continue;
      const double touch = 1.01 * (r[i] + r[j]);
      if (domain.displacement(x[i], x[j]).squaredNorm() <= touch * touch)
        parent_[root(static_cast<std::uint32_t>(i))] = root(j);
    }
  }
  held_.assign(n, 0);  // per root: does the cluster touch a wall?
  for (std::size_t i = 0; i < n; ++i)
    if (candidate_[i] && touches_a_wall(walls, domain, x[i], r[i])) held_[root(static_cast<std::uint32_t>(i))] = 1;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool deposited = candidate_[i] && held_[root(static_cast<std::uint32_t>(i))];
    flags[i] = static_cast<std::uint8_t>(deposited ? (flags[i] | flag_deposited) : (flags[i] & ~flag_deposited));
    count += deposited;
  }
  return count;
}

}  // namespace clog::analysis
