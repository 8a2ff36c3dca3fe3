#pragma once
/// @file
/// Verlet neighbour list built from cell lists: periodic, polydisperse, rebuilt automatically.

#include <cstdint>
#include <span>
#include <vector>

#include "clog/core/domain.hpp"
#include "clog/core/particle_store.hpp"

namespace clog {

class BinaryWriter;
class BinaryReader;

/// Half neighbour list (each pair once) of the pairs that can touch before the next rebuild:
///   |x_i − x_j| < r_i + r_j + skin   (minimum image).
///
/// Built with a cell list of edge >= 2 r_max + skin, one counting sort and a 27-cell stencil
/// (deduplicated on periodic axes only 1 or 2 cells wide). Stored in compressed rows: the
/// neighbours j of particle i are neighbors()[offsets()[i] .. offsets()[i+1]), all j > i in the
/// particle order of the store. Build and result are independent of the thread count.
///
/// The list stays valid while no particle has moved more than skin/2 since the build (then no pair
/// can have closed the skin) and while no particle was added, removed or re-sorted.
class NeighborList {
 public:
  /// skin > 0, m.
  explicit NeighborList(double skin);

  /// Rebuilds if the list is stale; returns true if it did.
  bool update(const ParticleStore& particles, const Domain& domain);
  /// Rebuilds unconditionally from the current positions.
  void build(const ParticleStore& particles, const Domain& domain);
  /// Whether some particle moved more than skin/2 or the store's layout changed since the build.
  bool stale(const ParticleStore& particles, const Domain& domain) const;

  /// The permutation that orders particles by cell (for cache-friendly re-sorting of the store);
  /// valid after a build, refers to the particle order at that build.
  std::span<const std::uint32_t> cell_order() const { return cell_particles_; }

  std::span<const std::uint32_t> offsets() const { return offsets_; }
  std::span<const std::uint32_t> neighbors() const { return neighbors_; }
  std::span<const std::uint32_t> neighbors_of(std::size_t i) const {
    return std::span(neighbors_).subspan(offsets_[i], offsets_[i + 1] - offsets_[i]);
  }
  std::size_t pair_count() const { return neighbors_.size(); }
  double skin() const { return skin_; }
  /// Number of builds so far (diagnostics and tests).
  std::uint64_t build_count() const { return build_count_; }

  /// The state needed to rebuild exactly the same list after a restart: the skin and the positions
  /// at the last build.
  void save(BinaryWriter& out) const;
  /// Rebuilds the saved list from the saved positions, pair for pair (same order, so sums over
  /// pairs give the same bits as in the run that saved it).
  static NeighborList restore(BinaryReader& in, const ParticleStore& particles, const Domain& domain);

 private:
  void build_from(std::span<const Vec3> positions, const ParticleStore& particles,
                  const Domain& domain);
  void bin_particles(std::span<const Vec3> positions, std::span<const double> radius,
                     const Domain& domain, double min_cell);

  double skin_;
  std::uint64_t build_count_ = 0;
  std::uint64_t built_layout_version_ = ~std::uint64_t{0};
  std::vector<Vec3> reference_position_;  // positions at the last build

  // cell grid
  std::array<int, 3> ncell_{};
  Vec3 cell_size_inv_;
  std::vector<std::uint32_t> cell_of_;         // cell index of each particle
  std::vector<std::uint32_t> cell_start_;      // CSR over cells
  std::vector<std::uint32_t> cell_particles_;  // particles sorted by cell
  std::vector<std::uint32_t> cell_fill_;       // counting-sort scratch
  std::vector<Vec3> cell_position_;            // positions in cell order
  std::vector<double> cell_radius_;            // radii in cell order

  // result
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> neighbors_;
  std::vector<std::vector<std::uint32_t>> thread_neighbors_;  // per-thread scratch, reused
  std::vector<std::size_t> thread_used_;                      // entries used in each
  bool sorted_ = false;  // particle i is the i-th in cell order
};

/// Reference O(N²) search of the same pairs, for tests only: (i, j) with i < j.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(
    const ParticleStore& particles, const Domain& domain, double skin);

}  // namespace clog
