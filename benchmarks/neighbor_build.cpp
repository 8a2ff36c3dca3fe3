/// @file
/// Benchmark of clog::NeighborList::build and of a traversal of its half list (Hookean repulsion),
/// on random polydisperse spheres in a fully periodic cube. Compared with LAMMPS's neighbour build
/// by benchmarks/lammps_neighbors.sh (same N, volume fraction, radii, skin, box).
///
/// Configuration (kept identical in lammps_neighbors.sh):
///   * radii uniform in [0.9, 1.1] (unit-agnostic length unit; the library has no length scale in
///     the neighbour search, so 1.0 rather than 1e-6 m keeps the numbers readable and lets LAMMPS
///     run in `units lj`);
///   * positions uniform in the box; overlaps are not avoided (at phi = 0.3 random placement
///     overlaps heavily — irrelevant for a neighbour benchmark, it only sets the pair density);
///   * cube side L from phi = N (4/3) pi <r^3> / L^3 with <r^3> = (1.1^4 - 0.9^4) / (4 * 0.2);
///   * skin = 0.1 * mean diameter = 0.2;
///   * fixed seeds (one per N and phi).
///
/// For every N, phi, thread count and ordering (as generated = "unsorted", or re-sorted by cell
/// with store.permute(list.cell_order()) = "sorted", as LAMMPS sorts its atoms spatially), the
/// median over repetitions of
///   build_s      one NeighborList::build;
///   traversal_s  one pass over the CSR half list: minimum-image distance of every pair and, when
///                the spheres overlap, F = k * overlap along the line of centres added to i and
///                subtracted from j; with several threads each thread accumulates into its own
///                force buffer (allocated once, outside the timed loop) and the buffers are
///                summed at the end (zeroing and reduction are timed).
///
/// Usage: clog_bench_neighbors [--max-n N] [--min-n N] [--out DIR] [--reps R] [--threads 1,2]
///                             [--wait-idle S]
/// Writes DIR/neighbor_build.csv and prints a table. --wait-idle S: before each configuration,
/// wait (at most S seconds) until the machine's CPUs have been < 10 % busy for 2 s in a row, so
/// that other jobs on a shared machine do not distort the figures.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "clog/core/domain.hpp"
#include "clog/core/neighbor_list.hpp"
#include "clog/core/particle_store.hpp"
#include "clog/core/rng.hpp"

#include "bench_common.hpp"

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;

constexpr double r_lo = 0.9, r_hi = 1.1;
constexpr double mean_diameter = r_lo + r_hi;  // 2 * (r_lo + r_hi) / 2
constexpr double skin = 0.1 * mean_diameter;
constexpr double stiffness = 1.0e3;  // k of the Hookean repulsion (value irrelevant to timing)

struct Options {
  std::size_t max_n = 1'000'000;
  std::size_t min_n = 0;
  std::string out = ".";
  int reps = 0;  // 0: automatic (more for small N)
  std::vector<int> threads = {1, 2};
  int wait_idle = 0;  // s; before each configuration, wait up to this long for an idle machine
};

Options parse(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_neighbors", "Neighbour-list build and pair traversal against N and threads "
                                                    "(compared with LAMMPS by run_neighbors.sh).");
  double max_n = double(o.max_n), min_n = double(o.min_n);
  cli.add("--max-n", max_n, "largest number of particles").range(0, 1e9);
  cli.add("--min-n", min_n, "smallest number of particles").range(0, 1e9);
  clog::bench::add_common_options(cli, o.out, o.wait_idle);
  cli.add("--reps", o.reps, "repetitions (0: automatic, more for small N)").range(0, 100000);
  cli.add("--threads", o.threads, "thread counts").range(1, 1024);
  clog::bench::parse_or_exit(cli, argc, argv);
  o.max_n = static_cast<std::size_t>(max_n);
  o.min_n = static_cast<std::size_t>(min_n);
  return o;
}

template <class F>
double median_time(int reps, F&& f) {
  f();  // warm-up: first-touch allocations, caches
  std::vector<double> t;
  for (int k = 0; k < reps; ++k) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return clog::bench::median(t);
}

double box_side(std::size_t n, double phi) {
  const double mean_r3 = (std::pow(r_hi, 4) - std::pow(r_lo, 4)) / (4.0 * (r_hi - r_lo));
  return std::cbrt(double(n) * 4.0 / 3.0 * std::numbers::pi * mean_r3 / phi);
}

clog::ParticleStore make_particles(std::size_t n, double side, std::uint64_t seed) {
  clog::Rng rng(seed);
  clog::ParticleStore s;
  for (std::size_t i = 0; i < n; ++i) {
    clog::NewParticle p;
    p.position = Vec3(rng.uniform(0.0, side), rng.uniform(0.0, side), rng.uniform(0.0, side));
    p.radius = rng.uniform(r_lo, r_hi);
    p.density = 1.0;
    s.add(p);
  }
  return s;
}

/// Per-thread force buffers of the traversal, allocated once per configuration.
struct Traversal {
  std::vector<std::vector<Vec3>> buffers;

  Traversal(int nthreads, std::size_t n) : buffers(std::size_t(nthreads)) {
    if (nthreads > 1)
      for (auto& b : buffers) b.assign(n, Vec3::Zero());
  }

  /// One pass over the half list; returns the number of overlapping pairs.
  std::size_t run(const clog::NeighborList& list, clog::ParticleStore& s, const clog::Domain& d) {
    const auto x = s.position();
    const auto r = s.radius();
    const auto force = s.force();
    const std::size_t n = x.size();
    const auto offsets = list.offsets();
    const auto nbr = list.neighbors();
    const int nthreads = int(buffers.size());
    std::size_t contacts = 0;
#pragma omp parallel num_threads(nthreads) reduction(+ : contacts)
    {
      const int t = omp_get_thread_num();
      Vec3* f = nthreads > 1 ? buffers[std::size_t(t)].data() : force.data();
      std::fill(f, f + n, Vec3::Zero());
      const std::size_t begin = n * std::size_t(t) / std::size_t(nthreads);
      const std::size_t end = n * std::size_t(t + 1) / std::size_t(nthreads);
      for (std::size_t i = begin; i < end; ++i) {
        const Vec3 xi = x[i];
        const double ri = r[i];
        Vec3 fi = Vec3::Zero();
        for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
          const std::uint32_t j = nbr[k];
          const Vec3 dx = d.displacement(xi, x[j]);
          const double cut = ri + r[j];
          const double dist2 = dx.squaredNorm();
          if (dist2 < cut * cut && dist2 > 0.0) {
            const double dist = std::sqrt(dist2);
            const Vec3 fij = (stiffness * (cut - dist) / dist) * dx;
            fi += fij;
            f[j] -= fij;
            ++contacts;
          }
        }
        f[i] += fi;
      }
      if (nthreads > 1) {
#pragma omp barrier
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
          Vec3 sum = buffers[0][i];
          for (std::size_t b = 1; b < buffers.size(); ++b) sum += buffers[b][i];
          force[i] = sum;
        }
      }
    }
    return contacts;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  const auto csv_path = std::filesystem::path(opt.out) / "neighbor_build.csv";
  std::ofstream csv = clog::bench::open_csv(csv_path);
  if (!csv) return 1;
  csv << clog::bench::csv_header(clog::bench::join_threads(opt.threads)) << "\n";
  csv << "code,n,phi,threads,sorted,build_s,traversal_s,pairs_per_particle\n";

  std::printf("%8s %5s %3s %6s %10s %9s %10s %9s %8s\n", "n", "phi", "thr", "sorted", "build_ms",
              "build_ns", "trav_ms", "trav_ns", "pairs/p");
  std::printf("%8s %5s %3s %6s %10s %9s %10s %9s %8s\n", "", "", "", "", "", "/particle", "",
              "/particle", "");

  const std::size_t sizes[] = {10'000, 100'000, 1'000'000};
  const double phis[] = {0.01, 0.3};
  for (const std::size_t n : sizes) {
    if (n > opt.max_n || n < opt.min_n) continue;
    const int reps = opt.reps > 0 ? opt.reps : (n <= 100'000 ? 15 : 7);
    for (std::size_t p = 0; p < std::size(phis); ++p) {
      const double phi = phis[p];
      const double side = box_side(n, phi);
      const clog::Domain domain(Vec3::Zero(), Vec3::Constant(side), {true, true, true});
      const std::uint64_t seed = 20240501u + 10u * n + p;
      clog::ParticleStore unsorted = make_particles(n, side, seed);
      clog::ParticleStore sorted = unsorted;
      {
        clog::NeighborList once(skin);
        once.build(sorted, domain);
        sorted.permute(once.cell_order());
      }
      for (int is_sorted = 0; is_sorted <= 1; ++is_sorted) {
        clog::ParticleStore& store = is_sorted ? sorted : unsorted;
        for (const int nthreads : opt.threads) {
          clog::bench::wait_idle_or_warn(opt.wait_idle);
          omp_set_num_threads(nthreads);
          clog::NeighborList list(skin);
          const double build_s = median_time(reps, [&] { list.build(store, domain); });
          Traversal trav(nthreads, n);
          std::size_t contacts = 0;
          const double trav_s = median_time(reps, [&] { contacts = trav.run(list, store, domain); });
          // Newton's third law: the forces sum to zero (a check that the traversal really ran).
          Vec3 total = Vec3::Zero();
          for (const Vec3& f : store.force()) total += f;
          const double ppp = double(list.pair_count()) / double(n);
          csv << "libclog," << n << "," << phi << "," << nthreads << "," << is_sorted << ","
              << build_s << "," << trav_s << "," << ppp << "\n"
              << std::flush;
          std::printf("%8zu %5.2f %3d %6d %10.3f %9.1f %10.3f %9.1f %8.3f   (contacts/p %.3f, "
                      "|sum F| %.1e)\n",
                      n, phi, nthreads, is_sorted, 1e3 * build_s, 1e9 * build_s / double(n),
                      1e3 * trav_s, 1e9 * trav_s / double(n), ppp,
                      double(contacts) / double(n), total.norm());
          std::fflush(stdout);
        }
      }
    }
  }
  std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}
