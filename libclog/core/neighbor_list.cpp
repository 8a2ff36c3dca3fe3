#include "clog/core/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/serialization.hpp"

namespace clog {

namespace {

// Particles from which the loops run in parallel: below it the work (~0.2 μs per particle for a
// build) is too small to pay for waking the threads.
constexpr std::size_t parallel_threshold = 4096;

// Cell coordinates next to c along one axis (c−1, c, c+1), each listed once: wrapped on a
// periodic axis, clipped on an open one. shift[m] is the offset of the periodic image of that cell
// that lies next to c (−L, 0 or +L). With 1 or 2 cells on a periodic axis one cell is next to c
// on both sides, so no single image is "the" neighbour: the caller then uses minimum images.
int axis_neighbors(int c, int n, bool periodic, double length, int out[3], double shift[3]) {
  int m = 0;
  for (int d = -1; d <= 1; ++d) {
    int k = c + d;
    double s = 0.0;
    if (periodic) {
      if (k < 0) k += n, s = -length;
      else if (k >= n) k -= n, s = length;
    } else if (k < 0 || k >= n) {
      continue;
    }
    if (std::find(out, out + m, k) != out + m) continue;
    out[m] = k;
    shift[m++] = s;
  }
  return m;
}

}  // namespace

NeighborList::NeighborList(double skin) : skin_(skin) {
  require_positive("NeighborList", "skin", skin);
}

bool NeighborList::stale(const ParticleStore& particles, const Domain& domain) const {
  if (particles.layout_version() != built_layout_version_) return true;
  const auto x = particles.position();
  const double limit2 = 0.25 * skin_ * skin_;
  const std::size_t n = x.size();
  const int nthreads = std::min(thread_count(n, parallel_threshold), 64);
  int moved[64] = {};  // one flag per thread
  parallel_region(nthreads, [&](int t, int nt) {
    for (std::size_t i = n * t / nt, end = n * (t + 1) / nt; i < end; ++i)
      moved[t] |= domain.displacement(x[i], reference_position_[i]).squaredNorm() > limit2;
  });
  for (int t = 0; t < nthreads; ++t)
    if (moved[t]) return true;
  return false;
}

bool NeighborList::update(const ParticleStore& particles, const Domain& domain) {
  if (!stale(particles, domain)) return false;
  build(particles, domain);
  return true;
}

void NeighborList::build(const ParticleStore& particles, const Domain& domain) {
  build_from(particles.position(), particles, domain);
}

void NeighborList::bin_particles(std::span<const Vec3> x, std::span<const double> radius,
                                 const Domain& domain, double min_cell) {
  static constexpr const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const double L = domain.length()[a];
    ncell_[a] = std::max(1, static_cast<int>(std::floor(L / min_cell)));
    // Minimum image needs L >= 2 × interaction range on a periodic axis, or a particle could meet
    // two images of the same neighbour.
    if (domain.periodic(a) && L < 2.0 * min_cell)
      throw_out_of_range("NeighborList", fmt::format("periodic length along {}", names[a]), L,
                         fmt::format(">= two neighbour cells, 2 (2 r_max + skin) = {} m",
                                     2.0 * min_cell));
  }
  // Very dilute, large boxes: cap the grid at ~8 cells per particle (and 2^27 cells) by coarsening
  // uniformly; larger cells stay correct, they only hold more candidates.
  const double max_cells = std::clamp(8.0 * double(x.size()), 4096.0, double(1 << 27));
  while (double(ncell_[0]) * ncell_[1] * ncell_[2] > max_cells)
    for (int a = 0; a < 3; ++a) ncell_[a] = std::max(1, ncell_[a] * 4 / 5);
  for (int a = 0; a < 3; ++a) cell_size_inv_[a] = ncell_[a] / domain.length()[a];
  const std::size_t n = x.size();
  const std::size_t ncells = std::size_t(ncell_[0]) * ncell_[1] * ncell_[2];
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  parallel_for(n, parallel_threshold, [&](std::size_t i) {
    int c[3];
    for (int a = 0; a < 3; ++a) {
      const int k = static_cast<int>(std::floor((x[i][a] - domain.lo()[a]) * cell_size_inv_[a]));
      c[a] = std::clamp(k, 0, ncell_[a] - 1);  // open axes: stragglers go to the edge cells
    }
    cell_of_[i] = static_cast<std::uint32_t>((c[2] * ncell_[1] + c[1]) * ncell_[0] + c[0]);
  });
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particles_.resize(n);
  // Counting sort, stable: particles keep their store order inside a cell.
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_particles_[cell_fill_[cell_of_[i]]++] = std::uint32_t(i);
  sorted_ = true;  // is the store in cell order (as Simulation keeps it)? then index = position
  for (std::size_t k = 0; k < n && sorted_; ++k) sorted_ = cell_particles_[k] == k;
  // Positions and radii in cell order: the pair search then streams through memory.
  cell_position_.resize(n);
  cell_radius_.resize(n);
  parallel_for(n, parallel_threshold, [&](std::size_t k) {
    cell_position_[k] = x[cell_particles_[k]];
    cell_radius_[k] = radius[cell_particles_[k]];
  });
}

void NeighborList::build_from(std::span<const Vec3> x, const ParticleStore& particles,
                              const Domain& domain) {
  const auto r = particles.radius();
  const std::size_t n = x.size();
  const double r_max = particles.max_radius();
  bin_particles(x, r, domain, 2.0 * r_max + skin_);

  // Shifted images are exact when every periodic axis has >= 3 cells; otherwise minimum images.
  bool minimum_image = false;
  for (int a = 0; a < 3; ++a) minimum_image |= domain.periodic(a) && ncell_[a] < 3;

  // Threads pay off only for large sets; small ones (and a busy machine) are faster serial.
  const int nthreads = thread_count(n, parallel_threshold);
  thread_neighbors_.resize(nthreads);
  thread_used_.resize(nthreads);
  offsets_.assign(n + 1, 0);

  parallel_region(nthreads, [&](int t, int) {
    auto& local = thread_neighbors_[t];
    std::size_t used = 0;  // entries of `local` filled
    // Contiguous, deterministic chunk of particles per thread.
    const std::size_t begin = n * t / nthreads, end = n * (t + 1) / nthreads;
    // The 27 (or fewer) cells around the current one as ranges of cell_particles_, each with the
    // periodic shift of its image next to the current cell.
    std::uint32_t cell_begin[27], cell_end[27];
    Vec3 cell_shift[27];
    int ncells = 0;
    std::uint32_t stencil_cell = ~0u;  // cell whose stencil is loaded (consecutive particles of a
                                       // sorted store share it)
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t ci = cell_of_[i];
      if (ci != stencil_cell) {
        stencil_cell = ci;
        const int c[3] = {int(ci % ncell_[0]), int(ci / ncell_[0] % ncell_[1]),
                          int(ci / ncell_[0] / ncell_[1])};
        int nb[3][3], count_nb[3];
        double sh[3][3];
        for (int a = 0; a < 3; ++a)
          count_nb[a] = axis_neighbors(c[a], ncell_[a], domain.periodic(a), domain.length()[a],
                                       nb[a], sh[a]);
        // Cells are numbered x fastest, so the x-neighbours (c−1, c, c+1) of a row are adjacent
        // in cell_particles_ unless the row wraps: one range of ~3 cells' particles instead of
        // three ranges of ~1 (short loops of random length are what costs time here).
        const bool x_row_contiguous = count_nb[0] == 3 && sh[0][0] == 0.0 && sh[0][2] == 0.0;
        ncells = 0;
        for (int kz = 0; kz < count_nb[2]; ++kz)
          for (int ky = 0; ky < count_nb[1]; ++ky) {
            const int row = (nb[2][kz] * ncell_[1] + nb[1][ky]) * ncell_[0];
            if (x_row_contiguous) {
              cell_begin[ncells] = cell_start_[row + c[0] - 1];
              cell_end[ncells] = cell_start_[row + c[0] + 2];
              cell_shift[ncells++] = Vec3(0.0, sh[1][ky], sh[2][kz]);
              continue;
            }
            for (int kx = 0; kx < count_nb[0]; ++kx) {
              cell_begin[ncells] = cell_start_[row + nb[0][kx]];
              cell_end[ncells] = cell_start_[row + nb[0][kx] + 1];
              cell_shift[ncells++] = Vec3(sh[0][kx], sh[1][ky], sh[2][kz]);
            }
          }
      }
      const Vec3 xi = x[i];
      const double ri = r[i] + skin_;
      // Branch-free emission: every candidate is written, the cursor advances only for a pair.
      // Room for all candidates is made first (the buffer only ever grows).
      std::size_t candidates = 0;
      for (int k = 0; k < ncells; ++k) candidates += cell_end[k] - cell_begin[k];
      if (used + candidates > local.size()) local.resize(2 * (used + candidates));
      std::uint32_t* const row_begin = local.data() + used;
      std::uint32_t* out = row_begin;
      for (int k = 0; k < ncells; ++k) {
        // Image of x_i shifted next to this cell: d = x_i − (x_j + shift), no rounding per pair.
        const Vec3 xs = xi - cell_shift[k];
        // In a store sorted by cell, index = position in cell order: the partners j > i are
        // exactly the tail of each range, and the test j > i disappears.
        const std::uint32_t first =
            sorted_ ? std::clamp(std::uint32_t(i + 1), cell_begin[k], cell_end[k]) : cell_begin[k];
        for (std::uint32_t m = first; m < cell_end[k]; ++m) {
          const std::uint32_t j = cell_particles_[m];
          const double cut = ri + cell_radius_[m];
          const double d2 = minimum_image ? domain.displacement(xi, cell_position_[m]).squaredNorm()
                                          : (xs - cell_position_[m]).squaredNorm();
          *out = j;
          out += (d2 < cut * cut) & (sorted_ || j > i);
        }
      }
      const auto count = std::uint32_t(out - row_begin);
      used += count;
      offsets_[i + 1] = count;
    }
    thread_used_[t] = used;
  });
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  neighbors_.resize(offsets_[n]);
  parallel_region(nthreads, [&](int t, int) {
    const std::size_t begin = n * t / nthreads;
    std::copy_n(thread_neighbors_[t].begin(), thread_used_[t], neighbors_.begin() + offsets_[begin]);
  });
  reference_position_.resize(n);
  parallel_for(n, parallel_threshold, [&](std::size_t i) { reference_position_[i] = x[i]; });
  built_layout_version_ = particles.layout_version();
  ++build_count_;
}

void NeighborList::save(BinaryWriter& out) const {
  out.write_tag("neighbor_list");
  out.write(skin_);
  out.write(build_count_);
  out.write_array(std::span<const Vec3>(reference_position_));
}

NeighborList NeighborList::restore(BinaryReader& in, const ParticleStore& particles,
                                   const Domain& domain) {
  in.expect_tag("neighbor_list");
  NeighborList list(in.read<double>());
  const auto builds = in.read<std::uint64_t>();
  std::vector<Vec3> reference;
  in.read_array(reference);
  if (reference.size() != particles.size())
    throw Error("NeighborList::restore: the state holds a different number of particles");
  list.build_from(reference, particles, domain);  // the same positions give the same list
  list.build_count_ = builds;
  return list;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(
    const ParticleStore& particles, const Domain& domain, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const auto x = particles.position();
  const auto r = particles.radius();
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      const double cut = r[i] + r[j] + skin;
      if (domain.displacement(x[i], x[j]).squaredNorm() < cut * cut) pairs.emplace_back(i, j);
    }
  return pairs;
}

}  // namespace clog
