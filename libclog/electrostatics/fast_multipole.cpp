#include "clog/electrostatics/fast_multipole.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <omp.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/units.hpp"
#include "fmm_expansions.hpp"
#include "fmm_rotation.hpp"
#include "p2p_kernel.hpp"

namespace clog::electrostatics {

namespace {

using detail::expansion_size;

/// One cell of the adaptive octree (breadth-first order: children contiguous, levels contiguous).
struct Cell {
  double center[3];       // geometric centre of the octree box (scaled coordinates)
  double half;            // half edge of the box
  double radius;          // max distance of its charges from the centre (+ reuse margin)
  std::uint32_t begin, end;  // its charges in tree order
  std::uint32_t child;    // first child (children contiguous); 0: leaf
  std::uint32_t parent;
  std::uint8_t children;  // number of children
  bool leaf() const { return children == 0; }
};

/// Dynamic-schedule parallel loop over [0, n) (load balance for uneven cells and lists).
template <class F>
void parallel_dynamic(std::size_t n, F&& f) {
  if (n < 2 || omp_get_max_threads() == 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t i = 0; i < n; ++i) f(i);
}

constexpr std::ptrdiff_t no_self = std::ptrdiff_t(1) << 60;

/// From this requested accuracy up, the near field between different leaves refines 1/ρ by one
/// Newton step (relative error ≤ 1.5·2⁻²⁸ ≈ 5.6e-9 in 1/ρ, 1.7e-8 in 1/ρ³: a fifth of the
/// request) instead of to full precision (≤ 2⁻⁵⁷); see p2p_mutual.
constexpr double newton_accuracy = 1e-7;

/// From this order up an M2L batch runs by rotation to the z axis (fmm_rotation.hpp): measured
/// 1.1× faster than the direct O(p⁴) contraction at order 10, 2.2× at 23, 3× at 31; and so do
/// M2M and L2L (eight children at once: 1.7× faster at 10, 2.6× at 15, 9× at 30; equal at 8).
constexpr int rotation_min_order = 10;

/// The error constant C of the rule accuracy = C θ^p (FastMultipole's documentation): 0.25, or
/// 1.5 for leaves of fewer than 16 charges.
double error_constant(int leaf_size) { return leaf_size > 0 && leaf_size < 16 ? 1.5 : 0.25; }

/// The order rule p = ⌈ln(accuracy / C) / ln θ⌉, clamped to [1, 40].
int order_from_accuracy(double accuracy, double theta, int leaf_size) {
  const double p = std::ceil(std::log(accuracy / error_constant(leaf_size)) / std::log(theta));
  return int(std::clamp(p, 1.0, double(detail::max_expansion_order)));
}

/// The default opening angle, and the highest order it is used with: finer requests keep p at
/// this order and shrink θ to (accuracy / C)^{1/p} (benchmarks/README.md, price of accuracy).
constexpr double default_opening_angle = 0.65;
constexpr int default_max_order = 30;

/// Error control (FmmParams::error_samples): the order aims at error_aim × the request and is
/// raised while the sampled error exceeds error_accept × the request. The first call's pilot
/// pass takes the order that error = C θ^p with C = pilot_error_constant gives, at least
/// pilot_min_order: optimistic (the easiest set measured, charges on a plane, has C ≈ 1e-6;
/// uniform and clustered sets 1e-4 … 1e-2), so that the pilot costs a fraction of the final pass.
/// After one pass the error is assumed to fall by θ^1.5 per order (measured at θ = 0.65 from
/// p = 5 to 20 on uniform, Plummer, plane and cake sets: 0.41 … 0.6 per order; the steeper end,
/// so that a second pass rarely overshoots below 0.02 × the request); after two, by the decay
/// measured between them.
constexpr double error_aim = 0.2, error_accept = 0.5, pilot_error_constant = 3e-7;
constexpr int pilot_min_order = 5;
/// The sample holds at least this many pairs' worth of direct sum (a few ms): at small N more
/// charges than error_samples, since a sample of 256 of 5000 Plummer charges was measured to
/// underestimate the error 2.5-fold (few charges carry most of the error).
constexpr std::size_t min_sample_pairs = std::size_t(1) << 23;
constexpr double default_decay_exponent = 1.5;
/// The constant C of error = C θ^p typical of 3-D sets at θ = 0.65 (measured 3.5e-4 … 5e-4 for
/// 1e5 uniform charges, up to 3e-3 for Plummer and cake sets): the order, θ and leaf size
/// reported before the first compute(), which chooses them by the cost model.
constexpr double typical_error_constant = 1e-3;
/// The cost model's error constant for a tree: C falls as the leaves grow (the near field, exact,
/// carries more of |E|): measured C ≈ 2e-3 at 24 charges per leaf, 2.5e-4 at 195, 1.5e-4 at 300
/// (uniform charges, θ 0.6 … 0.85), so C = constant_times_occupancy / (N / leaves), within
/// [1e-5, 1e-2]; the first controlled call measures it (FastMultipole, "Cost").
constexpr double default_constant_times_occupancy = 0.05;
double constant_for(double constant_times_occupancy, double occupancy) {
  return std::clamp(constant_times_occupancy / occupancy, 1e-5, 1e-2);
}

/// The cost model (FastMultipole, "Cost"): the seconds of one evaluation on one core, from the
/// interactions counted on the tree and its lists: the near field per pair of charges (in
/// different leaves or in one; mutual kernel, E and φ) and per pair of leaves, an M2L per
/// interaction and per (p' + 1)³ from rotation_min_order up (by rotation) or (p' + 1)⁴ below
/// (direct), P2M and L2P per charge and (p + 1)², M2M and L2L per cell and (p + 1)³. Fitted by
/// non-negative least squares to the measured near and far phases of 256 evaluations (θ 0.6 …
/// 0.85, leaves 128 and 512, orders 4 … 28; 5000, 2e4, 1e5 uniform and 1e5 Plummer charges) on
/// the project's machine (AMD EPYC, AVX-512, one thread, another job on the second core): 9 %
/// rms, 30 % at most; at fixed order its choice of (θ, leaf) costs 1 % more than the measured
/// best on average (benchmarks/README.md, "The FMM's cost model").
constexpr double seconds_per_near_pair = 5.85e-10, seconds_per_leaf_pair = 2.29e-7;
constexpr double seconds_per_m2l = 4.12e-8, seconds_per_m2l_rotated = 1.96e-10, seconds_per_m2l_direct = 5.11e-11;
constexpr double seconds_per_charge_expansion = 7.92e-10, seconds_per_cell_shift = 1.18e-9;
/// the tree and its lists: per charge, and per listed interaction (M2L and P2P)
constexpr double seconds_per_tree_charge = 5e-9, seconds_per_listed_interaction = 4.6e-8;
/// the direct sum (DirectSum, and the error control's sample): one ordered pair, E and φ
/// (measured 3.93e-10 s at 1000 … 24 000 charges, benchmarks/README.md, "The FMM's cost model")
constexpr double seconds_per_direct_pair = 3.93e-10;

struct CostEstimate {
  double near = 0.0, far = 0.0;
  double m2l = 0.0, p2p = 0.0;  // the (ordered) pairs of cells interacting by M2L and directly
  double total() const { return near + far; }
};

/// The order p' = ⌈p slope⌉ in [1, p] of an M2L of slope ln θ / ln ρ at order p: ρ^{p'} ≤ θ^p.
int own_order(double slope, int p) { return std::clamp(int(std::ceil(p * slope - 1e-9)), 1, p); }
/// One M2L at its own order p'.
double m2l_seconds(int own) {
  const double w = own + 1.0;
  return seconds_per_m2l +
         (own >= rotation_min_order ? seconds_per_m2l_rotated * w * w * w : seconds_per_m2l_direct * w * w * w * w);
}
/// P2M and L2P of n charges, M2M and L2L of `cells` cells, at order p.
double expansion_seconds(std::size_t n, std::size_t cells, int p) {
  const double p1 = p + 1.0;
  return seconds_per_charge_expansion * double(n) * p1 * p1 + seconds_per_cell_shift * double(cells) * p1 * p1 * p1;
}

/// The opening angles and leaf sizes the cost model chooses among (FastMultipole, "Cost"); an
/// opening angle is a candidate where the order it needs, at the typical error constant, is at
/// most default_max_order.
constexpr double candidate_opening_angles[] = {0.6, 0.65, 0.7, 0.75, 0.8, 0.85};
constexpr int candidate_leaf_sizes[] = {128, 512};

/// ⌈ln(error / C) / ln θ⌉ in [1, 40]
int order_at(double error, double constant, double theta) {
  const double p = std::ceil(std::log(error / constant) / std::log(theta));
  return int(std::clamp(p, 1.0, double(detail::max_expansion_order)));
}

double opening_angle_from_accuracy(double accuracy, int leaf_size) {
  if (order_from_accuracy(accuracy, default_opening_angle, leaf_size) <= default_max_order)
    return default_opening_angle;
  return std::pow(accuracy / error_constant(leaf_size), 1.0 / default_max_order);
}

}  // namespace

struct FastMultipole::Tree {
  std::size_t n = 0;
  double root_center[3] = {0, 0, 0};  // scaled
  double inv_size = 1.0;  // a power of two: scaled = x · inv_size, root edge 1
  double margin = 0.0;    // reuse margin, scaled
  std::vector<Cell> cells;
  std::vector<std::uint32_t> level_begin;  // cells of level l: [level_begin[l], level_begin[l+1])
  std::vector<std::uint32_t> leaves;
  std::vector<std::uint32_t> order, scratch_order;  // tree position → input index
  std::vector<std::uint8_t> octant;
  std::vector<Vec3> built_at;  // positions (SI) when the tree was built
  // charges in tree order, scaled: x y z q r and the sums ex ey ez φ
  std::vector<double> x, y, z, q, r, ex, ey, ez, phi;
  std::vector<double> m_re, m_im, l_re, l_im;  // expansions, expansion_size(p) per cell
  std::vector<std::uint32_t> m2l_begin, m2l_source, p2p_begin, p2p_source;
  // Each M2L's slope a = ln θ / ln ρ (ρ = (R_A + R_B)/d < θ): at order p it gets the order
  // p' = ⌈p a⌉ ≤ p, so that ρ^{p'} ≤ θ^p (aligned with m2l_source; each target's list sorted by
  // slope, hence by p' at any p), and the orders at the current p.
  std::vector<float> m2l_slope;
  std::vector<std::uint8_t> m2l_order;
  std::array<std::size_t, detail::max_expansion_order + 1> m2l_order_count{};  // M2L per own order
  int counted_order = 0;  // the p of m2l_order and m2l_order_count (0: none since the lists)
  struct M2lPair {
    std::uint32_t target, source;
    float slope;
  };
  std::vector<M2lPair> m2l_pairs, m2l_sorted;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> p2p_pairs;
  double log_theta = 0.0;  // ln θ
  // near field: leaf pairs a ≤ b (each unordered pair once, evaluated mutually), their cost
  // prefix sums (charges_a × charges_b) and per-thread sums (4 n per thread)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> near_pairs;
  std::vector<double> near_cost, thread_sums;
  std::vector<std::uint32_t> scratch_counts, scratch_fill;  // counting-sort scratch
  // far field (M2L, L2L, L2P) at the current order, kept apart from the near field (P2P) so that
  // the order can be raised without redoing the near field
  std::vector<double> far_x, far_y, far_z, far_phi;
  // error control: the sampled charges (tree positions) and their exact E, φ (direct sum)
  std::vector<std::uint32_t> sample;
  std::vector<std::uint8_t> sampled_path;  // 1: a leaf holding a sampled charge, or its ancestor
  std::vector<double> exact;  // the sample's x, y, z, r and exact ex, ey, ez, φ (9 per sample)

  void build(const ChargeSet& c, int leaf_size, double reuse_distance);
  void traverse(double theta);
  void assign_orders(int p);
  CostEstimate modeled_cost(int p);  // assign_orders(p) first when the orders are of another p
  void far_field(int p, bool sample_only);
  void near_field(bool spheres, bool newton, bool with_potential);
  void sample_exact(std::size_t count, bool spheres);
  double sampled_error(bool with_potential, bool sample_only) const;
  template <class Sink>
  void visit(std::uint32_t a, std::uint32_t b, double theta, std::uint32_t leaf_limit, Sink& sink) const;
  CostEstimate estimated_cost(double theta, int p, std::uint32_t leaf_limit) const;
  // cells of the tree whose leaves hold at most leaf_limit charges (0: the tree's own): whether
  // cell c is one of them, and how many cells and leaves it has
  bool in_tree(std::uint32_t c, std::uint32_t leaf_limit) const {
    return c == 0 || cells[cells[c].parent].end - cells[cells[c].parent].begin > leaf_limit;
  }
  std::pair<std::size_t, std::size_t> cells_and_leaves(std::uint32_t leaf_limit) const;
  static void to_csr(std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs, std::size_t cells,
                     std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& source);
};

void FastMultipole::Tree::build(const ChargeSet& c, int leaf_size, double reuse_distance) {
  n = c.position.size();
  Vec3 lo = c.position[0], hi = c.position[0];
  for (const Vec3& p : c.position) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // Scale by a power of two (exact: the scaled differences in P2P round exactly as DirectSum's)
  // so that the root box has an edge in [1/2, 1); the box is the charges' bounding cube.
  const double edge = std::max((hi - lo).maxCoeff(), std::numeric_limits<double>::min());
  inv_size = std::ldexp(1.0, -std::ilogb(edge) - 1);  // edge · inv_size ∈ [1/2, 1)
  for (int a = 0; a < 3; ++a) root_center[a] = 0.5 * (lo[a] + hi[a]) * inv_size;
  margin = reuse_distance * inv_size;
  built_at.assign(c.position.begin(), c.position.end());

  // scaled positions in input order (stored in x, y, z for now)
  x.resize(n), y.resize(n), z.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = c.position[i][0] * inv_size;
    y[i] = c.position[i][1] * inv_size;
    z[i] = c.position[i][2] * inv_size;
  }
  order.resize(n), scratch_order.resize(n), octant.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);

  // Breadth-first refinement: a cell with more than leaf_size charges is split into its
  // non-empty octants (counting sort of its charges), down to a box 2⁻⁴⁰ of the root.
  cells.clear();
  level_begin.assign(1, 0);
  const double root_half = 0.5 * edge * inv_size * (1.0 + 1e-12);
  cells.push_back({{root_center[0], root_center[1], root_center[2]}, root_half, 0.0, 0, std::uint32_t(n), 0, 0, 0});
  for (std::size_t ci = 0; ci < cells.size(); ++ci) {
    Cell cell = cells[ci];
    const std::uint32_t count = cell.end - cell.begin;
    if (count <= std::uint32_t(leaf_size) || cell.half < 0x1p-42) continue;
    std::uint32_t counts[8] = {};
    for (std::uint32_t s = cell.begin; s < cell.end; ++s) {
      const std::uint32_t i = order[s];
      const int o = (x[i] >= cell.center[0]) | (y[i] >= cell.center[1]) << 1 | (z[i] >= cell.center[2]) << 2;
      octant[s] = std::uint8_t(o);
      ++counts[o];
    }
    std::uint32_t start[8], fill[8];
    start[0] = cell.begin;
    for (int o = 1; o < 8; ++o) start[o] = start[o - 1] + counts[o - 1];
    std::copy(start, start + 8, fill);
    for (std::uint32_t s = cell.begin; s < cell.end; ++s) scratch_order[fill[octant[s]]++] = order[s];
    std::copy(scratch_order.begin() + cell.begin, scratch_order.begin() + cell.end, order.begin() + cell.begin);
    const auto first = std::uint32_t(cells.size());
    std::uint8_t k = 0;
    for (int o = 0; o < 8; ++o) {
      if (!counts[o]) continue;
      const double h = 0.5 * cell.half;
      Cell child{{cell.center[0] + ((o & 1) ? h : -h), cell.center[1] + ((o & 2) ? h : -h),
                  cell.center[2] + ((o & 4) ? h : -h)},
                 h, 0.0, start[o], start[o] + counts[o], 0, std::uint32_t(ci), 0};
      cells.push_back(child);
      ++k;
    }
    cells[ci].child = first;
    cells[ci].children = k;
  }
  // levels: breadth-first order makes each level a contiguous range (box sizes halve per level)
  level_begin.assign(1, 0);
  for (std::uint32_t ci = 1; ci < cells.size(); ++ci)
    if (cells[ci].half != cells[ci - 1].half) level_begin.push_back(ci);
  level_begin.push_back(std::uint32_t(cells.size()));
  leaves.clear();
  for (std::uint32_t ci = 0; ci < cells.size(); ++ci)
    if (cells[ci].leaf()) leaves.push_back(ci);
  // radii bottom-up: leaves from their charges, parents enclosing their children's spheres
  for (std::size_t ci = cells.size(); ci-- > 0;) {
    Cell& cell = cells[ci];
    double rad = 0.0;
    if (cell.leaf()) {
      for (std::uint32_t s = cell.begin; s < cell.end; ++s) {
        const std::uint32_t i = order[s];
        const double dx = x[i] - cell.center[0], dy = y[i] - cell.center[1], dz = z[i] - cell.center[2];
        rad = std::max(rad, dx * dx + dy * dy + dz * dz);
      }
      rad = std::sqrt(rad) + margin;
    } else {
      for (std::uint32_t k = cell.child; k < cell.child + cell.children; ++k) {
        const Cell& ch = cells[k];
        const double dx = ch.center[0] - cell.center[0], dy = ch.center[1] - cell.center[1],
                     dz = ch.center[2] - cell.center[2];
        rad = std::max(rad, std::sqrt(dx * dx + dy * dy + dz * dz) + ch.radius);
      }
    }
    cell.radius = rad;
  }
}

// Dual tree traversal (Dehnen 2002, Sec. 3.2): one-sided, every ordered pair of cells exactly
// once, each accepted pair to sink.m2l(a, b, ρ), each pair of leaves to sink.p2p(a, b). A cell
// of at most `leaf_limit` charges counts as a leaf (0: the tree's own leaves), so that one tree
// serves the cost model's estimates for every larger leaf size.
template <class Sink>
void FastMultipole::Tree::visit(std::uint32_t a, std::uint32_t b, double theta, std::uint32_t leaf_limit,
                                Sink& sink) const {
  const Cell& A = cells[a];
  const Cell& B = cells[b];
  const bool a_leaf = A.leaf() || A.end - A.begin <= leaf_limit, b_leaf = B.leaf() || B.end - B.begin <= leaf_limit;
  if (a == b) {
    if (a_leaf) {
      sink.p2p(a, a);
      return;
    }
    for (std::uint32_t i = A.child; i < A.child + A.children; ++i)
      for (std::uint32_t j = A.child; j < A.child + A.children; ++j) visit(i, j, theta, leaf_limit, sink);
    return;
  }
  const double dx = A.center[0] - B.center[0], dy = A.center[1] - B.center[1], dz = A.center[2] - B.center[2];
  const double sum = A.radius + B.radius, d2 = dx * dx + dy * dy + dz * dz;
  if (sum * sum < theta * theta * d2) {  // acceptance criterion
    sink.m2l(a, b, std::sqrt(sum * sum / d2));
    return;
  }
  if (a_leaf && b_leaf) {
    sink.p2p(a, b);
    return;
  }
  if (b_leaf || (!a_leaf && A.radius >= B.radius)) {
    for (std::uint32_t i = A.child; i < A.child + A.children; ++i) visit(i, b, theta, leaf_limit, sink);
  } else {
    for (std::uint32_t j = B.child; j < B.child + B.children; ++j) visit(a, j, theta, leaf_limit, sink);
  }
}

void FastMultipole::Tree::to_csr(std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                                 std::size_t n_cells, std::vector<std::uint32_t>& begin,
                                 std::vector<std::uint32_t>& source) {
  begin.assign(n_cells + 1, 0);
  for (const auto& [t, s] : pairs) ++begin[t + 1];
  for (std::size_t k = 0; k < n_cells; ++k) begin[k + 1] += begin[k];
  source.resize(pairs.size());
  std::vector<std::uint32_t>& fill = begin;  // reuse: shift back afterwards
  for (const auto& [t, s] : pairs) source[fill[t]++] = s;
  for (std::size_t k = n_cells; k > 0; --k) begin[k] = begin[k - 1];
  begin[0] = 0;
}

void FastMultipole::Tree::traverse(double theta) {
  log_theta = std::log(theta);
  counted_order = 0;
  m2l_pairs.clear();
  p2p_pairs.clear();
  // the order this pair needs at order p is ⌈p ln θ / ln ρ⌉: ρ^{p'} ≤ θ^p (adaptive order; the
  // error bound of the acceptance criterion is kept, at lower cost for well-separated pairs)
  struct Lists {
    Tree& t;
    void m2l(std::uint32_t a, std::uint32_t b, double rho) {
      t.m2l_pairs.push_back({a, b, rho > 0.0 ? float(t.log_theta / std::log(rho)) : 0.0f});
    }
    void p2p(std::uint32_t a, std::uint32_t b) { t.p2p_pairs.emplace_back(a, b); }
  } lists{*this};
  visit(0, 0, theta, 0, lists);
  near_pairs.clear();
  near_cost.assign(1, 0.0);
  for (const auto& [a, b] : p2p_pairs)  // the traversal is symmetric: (a, b) and (b, a) both occur
    if (a <= b) {
      near_pairs.emplace_back(a, b);
      near_cost.push_back(near_cost.back() + double(cells[a].end - cells[a].begin) * (cells[b].end - cells[b].begin));
    }
  // M2L lists per target, each sorted by slope (counting sorts: by the slope in 1/slope_bins
  // steps, then stably by target), so that a batch of eight sources shares nearly the same order
  // at any p (within one: the batch takes its largest)
  {
    constexpr std::size_t slope_bins = 1024;
    auto bin = [](float slope) { return std::min(slope_bins - 1, std::size_t(double(slope) * slope_bins)); };
    std::vector<std::uint32_t>& by_slope = scratch_counts;
    by_slope.assign(slope_bins + 1, 0);
    for (const M2lPair& m : m2l_pairs) ++by_slope[bin(m.slope) + 1];
    for (std::size_t k = 1; k < by_slope.size(); ++k) by_slope[k] += by_slope[k - 1];
    m2l_sorted.resize(m2l_pairs.size());
    for (const M2lPair& m : m2l_pairs) m2l_sorted[by_slope[bin(m.slope)]++] = m;
    m2l_begin.assign(cells.size() + 1, 0);
    for (const M2lPair& m : m2l_sorted) ++m2l_begin[m.target + 1];
    for (std::size_t k = 0; k < cells.size(); ++k) m2l_begin[k + 1] += m2l_begin[k];
    m2l_source.resize(m2l_sorted.size());
    m2l_slope.resize(m2l_sorted.size());
    std::vector<std::uint32_t>& fill = scratch_fill;
    fill.assign(m2l_begin.begin(), m2l_begin.end() - 1);
    for (const M2lPair& m : m2l_sorted) {
      m2l_source[fill[m.target]] = m.source;
      m2l_slope[fill[m.target]++] = m.slope;
    }
  }
  to_csr(p2p_pairs, cells.size(), p2p_begin, p2p_source);
}

void FastMultipole::Tree::assign_orders(int p) {
  m2l_order.resize(m2l_slope.size());
  m2l_order_count.fill(0);
  for (std::size_t k = 0; k < m2l_slope.size(); ++k) {
    m2l_order[k] = std::uint8_t(own_order(m2l_slope[k], p));
    ++m2l_order_count[m2l_order[k]];
  }
  counted_order = p;
}

// The cost model's seconds of an evaluation at order p with the current lists (near field, far
// field): the pairs counted in near_cost, the M2L at their own orders (counted by assign_orders
// at p), the expansions of every charge and the shifts of every cell.
CostEstimate FastMultipole::Tree::modeled_cost(int p) {
  if (counted_order != p) assign_orders(p);
  CostEstimate cost;
  cost.near = seconds_per_near_pair * near_cost.back() + seconds_per_leaf_pair * double(near_pairs.size());
  for (int own = 1; own <= p; ++own) cost.far += double(m2l_order_count[std::size_t(own)]) * m2l_seconds(own);
  cost.far += expansion_seconds(n, cells.size(), p);
  return cost;
}

// The cost model's estimate at θ and order p for leaves of at most `leaf_limit` charges (0: the
// tree's own), without making the lists: the interactions of the targets in every stride-th cell
// of the first level with at least 512 cells (16 of them taken: the estimate then costs about a
// thirtieth of the lists), scaled by N over their charges; on smaller trees all of them.
std::pair<std::size_t, std::size_t> FastMultipole::Tree::cells_and_leaves(std::uint32_t leaf_limit) const {
  std::size_t in = 0, leaves_in = 0;
  for (std::uint32_t c = 0; c < cells.size(); ++c)
    if (in_tree(c, leaf_limit)) ++in, leaves_in += cells[c].leaf() || cells[c].end - cells[c].begin <= leaf_limit;
  return {in, leaves_in};
}

CostEstimate FastMultipole::Tree::estimated_cost(double theta, int p, std::uint32_t leaf_limit) const {
  struct Counter {
    const Tree& t;
    double log_theta;
    int p;
    double pairs = 0, leaf_pairs = 0, m2l_time = 0, m2l_count = 0, p2p_count = 0;
    void m2l(std::uint32_t, std::uint32_t, double rho) {
      m2l_time += m2l_seconds(own_order(rho > 0.0 ? log_theta / std::log(rho) : 0.0, p));
      ++m2l_count;
    }
    void p2p(std::uint32_t a, std::uint32_t b) {  // per unordered pair, as near_cost
      const double w = a == b ? 1.0 : 0.5;
      pairs += w * double(t.cells[a].end - t.cells[a].begin) * double(t.cells[b].end - t.cells[b].begin);
      leaf_pairs += w;
      ++p2p_count;
    }
  } counter{*this, std::log(theta), p};
  constexpr std::size_t sampled_targets = 16;
  double scale = 1.0;
  bool sampled = false;
  for (std::size_t lev = 0; lev + 1 < level_begin.size() && !sampled; ++lev) {
    std::vector<std::uint32_t> level;
    for (std::uint32_t c = level_begin[lev]; c < level_begin[lev + 1]; ++c)
      if (in_tree(c, leaf_limit)) level.push_back(c);
    if (level.size() < 512) continue;
    const std::size_t stride = level.size() / sampled_targets;
    double charges = 0.0;
    for (std::size_t k = 0; k < level.size(); k += stride) {
      visit(level[k], 0, theta, leaf_limit, counter);
      charges += double(cells[level[k]].end - cells[level[k]].begin);
    }
    scale = double(n) / charges;
    sampled = true;
  }
  if (!sampled) visit(0, 0, theta, leaf_limit, counter);
  CostEstimate cost;
  cost.near = scale * (seconds_per_near_pair * counter.pairs + seconds_per_leaf_pair * counter.leaf_pairs);
  cost.far = scale * counter.m2l_time + expansion_seconds(n, cells_and_leaves(leaf_limit).first, p);
  cost.m2l = scale * counter.m2l_count, cost.p2p = scale * counter.p2p_count;
  return cost;
}

// The far field at order p: P2M in the leaves, M2M up, M2L from the lists, L2L down, L2P into
// far_x … far_phi (the charges in tree order, scaled; sums without 1/(4π ε)). `sample_only`: M2L,
// L2L and L2P only on the sampled charges' paths (sampled_path; the pilot pass of the error
// control, a tenth of the M2L at 1e5 charges), zero elsewhere.
void FastMultipole::Tree::far_field(int p, bool sample_only) {
  const std::size_t ne = expansion_size(p), n_cells = cells.size();
  for (auto* v : {&m_re, &m_im, &l_re, &l_im}) v->resize(n_cells * ne);
  // (each cell's expansions are zeroed by the thread that first writes them, not here)
  assign_orders(p);

  // Upward pass: P2M in the leaves, M2M level by level from the finest.
  const std::size_t levels = level_begin.size() - 1;
  for (std::size_t lev = levels; lev-- > 0;) {
    const std::uint32_t lo = level_begin[lev], hi = level_begin[lev + 1];
    parallel_dynamic(hi - lo, [&](std::size_t k) {
      const Cell& cell = cells[lo + k];
      double* mr = &m_re[(lo + k) * ne];
      double* mi = &m_im[(lo + k) * ne];
      std::fill_n(mr, ne, 0.0), std::fill_n(mi, ne, 0.0);
      if (cell.leaf()) {
        detail::p2m(&x[cell.begin], &y[cell.begin], &z[cell.begin], &q[cell.begin], cell.end - cell.begin,
                    cell.center, 1.0 / cell.half, p, mr, mi);
      } else {
        const double* child_re[8];
        const double* child_im[8];
        double shift[8][3];
        for (int w = 0; w < cell.children; ++w) {
          const std::uint32_t ch = cell.child + std::uint32_t(w);
          child_re[w] = &m_re[ch * ne], child_im[w] = &m_im[ch * ne];
          for (int a = 0; a < 3; ++a) shift[w][a] = (cells[ch].center[a] - cell.center[a]) / cell.half;
        }
        // h_child = h / 2; by rotation (O(p³)) from the order where it pays, as M2L below
        if (p >= rotation_min_order) detail::m2m_rotated(child_re, child_im, shift, 0.5, cell.children, p, mr, mi);
        else detail::m2m(child_re, child_im, shift, 0.5, cell.children, p, mr, mi);
      }
      detail::fill_negative(p, mr, mi);
    });
  }

  // M2L from the interaction lists, eight sources at a time: by rotation to the z axis (O(p³))
  // from order rotation_min_order up, directly (O(p⁴)) below; the rotated batches of a target
  // share one lane accumulator, summed once at the end of its list.
  parallel_dynamic(n_cells, [&](std::size_t a) {
    const Cell& A = cells[a];
    constexpr int W = detail::m2l_lanes;
    const double* src_re[W];
    const double* src_im[W];
    double d[W][3], ratio[W];
    double* lr = &l_re[a * ne];
    double* li = &l_im[a * ne];
    std::fill_n(lr, ne, 0.0), std::fill_n(li, ne, 0.0);
    const std::uint32_t begin = m2l_begin[a], end = m2l_begin[a + 1];
    if (begin == end || (sample_only && !sampled_path[a])) return;
    // the list is sorted by slope: orders rise along it, within one between neighbours
    const int p_target = *std::max_element(&m2l_order[begin], &m2l_order[end]);
    thread_local std::vector<double> acc;
    bool rotated = false;
    for (std::uint32_t k0 = begin; k0 < end; k0 += W) {
      const int count = int(std::min<std::uint32_t>(W, end - k0));
      int p_batch = 1;
      for (int w = 0; w < count; ++w) {
        const std::uint32_t b = m2l_source[k0 + std::uint32_t(w)];
        const Cell& B = cells[b];
        src_re[w] = &m_re[b * ne], src_im[w] = &m_im[b * ne];
        for (int axis = 0; axis < 3; ++axis) d[w][axis] = (A.center[axis] - B.center[axis]) / A.half;
        ratio[w] = B.half / A.half;
        p_batch = std::max(p_batch, int(m2l_order[k0 + std::uint32_t(w)]));
      }
      if (p_batch >= rotation_min_order) {
        if (!rotated) acc.assign(expansion_size(p_target) * W, 0.0), rotated = true;
        detail::m2l_rotated_batch(src_re, src_im, d, ratio, count, p_batch, acc.data());
      } else {
        detail::m2l_batch(src_re, src_im, d, ratio, count, p_batch, lr, li);
      }
    }
    if (rotated) detail::m2l_rotated_finish(acc.data(), p_target, lr, li);
  });

  // Downward pass, level by level from the root: a cell's local expansion is complete (its own
  // M2L and its parent's L2L), so it is pushed to its children.
  for (std::size_t lev = 0; lev < levels; ++lev) {
    const std::uint32_t lo = level_begin[lev], hi = level_begin[lev + 1];
    parallel_dynamic(hi - lo, [&](std::size_t k) {
      const std::size_t ci = lo + k;
      const Cell& cell = cells[ci];
      if (sample_only && !sampled_path[ci]) return;
      detail::fill_negative(p, &l_re[ci * ne], &l_im[ci * ne]);
      if (cell.leaf()) return;
      double* child_re[8];
      double* child_im[8];
      double shift[8][3];
      for (int w = 0; w < cell.children; ++w) {
        const std::uint32_t ch = cell.child + std::uint32_t(w);
        child_re[w] = &l_re[ch * ne], child_im[w] = &l_im[ch * ne];
        for (int a = 0; a < 3; ++a) shift[w][a] = (cells[ch].center[a] - cell.center[a]) / cell.half;
      }
      if (p >= rotation_min_order)
        detail::l2l_rotated(&l_re[ci * ne], &l_im[ci * ne], shift, 0.5, cell.children, p, child_re, child_im);
      else
        detail::l2l(&l_re[ci * ne], &l_im[ci * ne], shift, 0.5, cell.children, p, child_re, child_im);
    });
  }

  // L2P in the leaves.
  for (auto* v : {&far_x, &far_y, &far_z, &far_phi}) v->assign(n, 0.0);
  parallel_dynamic(leaves.size(), [&](std::size_t k) {
    const std::uint32_t a = leaves[k];
    if (sample_only && !sampled_path[a]) return;
    const Cell& A = cells[a];
    const std::size_t b0 = A.begin, nt = A.end - A.begin;
    detail::l2p(&l_re[a * ne], &l_im[a * ne], A.center, 1.0 / A.half, p, &x[b0], &y[b0], &z[b0], nt, &far_x[b0],
                &far_y[b0], &far_z[b0], &far_phi[b0]);
  });
}

// The near field into ex … phi (φ only `with_potential`: the field-only kernels skip its
// operations): each pair of leaves once (mutual kernel; a leaf with itself one-sided). Threads
// take contiguous, equal-cost runs of the pair list and sum into their own buffers (deterministic
// for a given thread count).
void FastMultipole::Tree::near_field(bool spheres, bool newton, bool with_potential) {
  for (auto* v : {&ex, &ey, &ez, &phi}) v->assign(n, 0.0);
  // Thread 0 adds to ex … phi directly, the others to their own buffers, summed after.
  const int threads = thread_count(near_pairs.size(), 16);
  thread_sums.assign(std::size_t(threads - 1) * 4 * n, 0.0);
  parallel_region(threads, [&](int th, int nth) {
    const double total = near_cost.back();
    const auto first = std::size_t(std::lower_bound(near_cost.begin(), near_cost.end() - 1, total * th / nth) - near_cost.begin());
    const auto last = std::size_t(std::lower_bound(near_cost.begin(), near_cost.end() - 1, total * (th + 1) / nth) - near_cost.begin());
    double* sums = th == 0 ? nullptr : &thread_sums[std::size_t(th - 1) * 4 * n];
    double* sx = th == 0 ? ex.data() : sums;
    double* sy = th == 0 ? ey.data() : sums + n;
    double* sz = th == 0 ? ez.data() : sums + 2 * n;
    double* sp = !with_potential ? nullptr : th == 0 ? phi.data() : sums + 3 * n;
    for (std::size_t k = first; k < (th + 1 == nth ? near_pairs.size() : last); ++k) {
      const auto [a, b] = near_pairs[k];
      const Cell& A = cells[a];
      const Cell& B = cells[b];
      const std::size_t a0 = A.begin, s0 = B.begin;
      const detail::TargetArrays targets{&x[a0], &y[a0], &z[a0], spheres ? &r[a0] : nullptr, sx + a0, sy + a0, sz + a0,
                                         sp ? sp + a0 : nullptr};
      const detail::SourceArrays sources{&x[s0], &y[s0], &z[s0], &q[s0], spheres ? &r[s0] : nullptr};
      if (a == b)
        detail::p2p(targets, A.end - A.begin, sources, B.end - B.begin, 0);
      else
        detail::p2p_mutual(targets, &q[a0], A.end - A.begin, sources,
                           {sx + s0, sy + s0, sz + s0, sp ? sp + s0 : nullptr}, B.end - B.begin, newton);
    }
  });
  for (int th = 1; th < threads; ++th) {
    const double* sums = &thread_sums[std::size_t(th - 1) * 4 * n];
    for (std::size_t s = 0; s < n; ++s)
      ex[s] += sums[s], ey[s] += sums[n + s], ez[s] += sums[2 * n + s], phi[s] += sums[3 * n + s];
  }
}

// The exact E and φ at `count` charges spread evenly over the tree order (so over the leaves),
// one at a random place in each equal run of it,
// by the direct sum over all charges: the reference of sampled_error. All charges when
// count ≥ n. The sampled charges are gathered so that the kernel runs 16 targets at once; their
// own term is zero for point charges (coincident) and, for spheres, the field of the uniformly
// charged sphere of radius 2r at its centre (zero) and its potential 3q/(4r), subtracted.
void FastMultipole::Tree::sample_exact(std::size_t count, bool spheres) {
  count = std::min(count, n);
  sample.resize(count);
  // one charge at a pseudo-random place in each of `count` equal runs of the tree order: a fixed
  // place would always take the same corner of a leaf (the octant order), where the far-field
  // error is largest (measured: a 2.5-fold overestimate at 1e5 uniform charges)
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t k = 0; k < count; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;  // LCG (Knuth's MMIX)
    const double u = double(state >> 11) * 0x1p-53;
    sample[k] = std::uint32_t(std::min(n - 1, std::size_t((double(k) + u) * double(n) / double(count))));
  }
  exact.assign(9 * count, 0.0);  // x y z r of the sample, then ex ey ez φ
  double *sx = exact.data(), *sy = sx + count, *sz = sy + count, *sr = sz + count;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t s = sample[k];
    sx[k] = x[s], sy[k] = y[s], sz[k] = z[s], sr[k] = r[s];
  }
  // the leaves holding sampled charges and their ancestors
  sampled_path.assign(cells.size(), 0);
  for (const std::uint32_t a : leaves)
    if (std::lower_bound(sample.begin(), sample.end(), cells[a].begin) != std::lower_bound(sample.begin(), sample.end(), cells[a].end))
      for (std::uint32_t c = a; !sampled_path[c]; c = cells[c].parent) {
        sampled_path[c] = 1;
        if (c == 0) break;
      }
  double* sums = sr + count;
  const detail::SourceArrays sources{x.data(), y.data(), z.data(), q.data(), spheres ? r.data() : nullptr};
  constexpr std::size_t chunk = 16;
  parallel_dynamic((count + chunk - 1) / chunk, [&](std::size_t c) {
    const std::size_t k0 = c * chunk, m = std::min(chunk, count - k0);
    const detail::TargetArrays targets{sx + k0, sy + k0, sz + k0, spheres ? sr + k0 : nullptr,
                                       sums + k0, sums + count + k0, sums + 2 * count + k0, sums + 3 * count + k0};
    detail::p2p(targets, m, sources, n, no_self);
  });
  if (spheres)
    for (std::size_t k = 0; k < count; ++k)
      if (sr[k] > 0.0) sums[3 * count + k] -= 0.75 * q[sample[k]] / sr[k];
}

// The relative L2 error of the field over all charges, estimated from the sample:
// [(n/S) Σ_sample |E − E_exact|²]^{1/2} / [Σ_all |E|²]^{1/2}, and, when the potential is asked
// for, the same for φ: the larger of the two. The denominators run over all charges (the field's
// norm is dominated by the few closest pairs, which a sample would miss; the error, a far-field
// one, is spread evenly). `sample_only` (the far field only on the sample's paths): Σ_all |E|² as
// Σ_all |E_near|² + (n/S) Σ_sample (|E_exact|² − |E_near|²), the near part exact, the rest from
// the sample.
double FastMultipole::Tree::sampled_error(bool with_potential, bool sample_only) const {
  const std::size_t count = sample.size();
  const double* sums = exact.data() + 4 * count;  // ex ey ez φ of the sample (sample_exact)
  const double scale = double(n) / double(std::max<std::size_t>(count, 1));
  double field_norm = 0.0, potential_norm = 0.0, field_err = 0.0, potential_err = 0.0;
  if (sample_only) {
    double near_field = 0.0, near_potential = 0.0, rest_field = 0.0, rest_potential = 0.0;
    for (std::size_t s = 0; s < n; ++s)
      near_field += ex[s] * ex[s] + ey[s] * ey[s] + ez[s] * ez[s], near_potential += phi[s] * phi[s];
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t s = sample[k];
      rest_field += sums[k] * sums[k] + sums[count + k] * sums[count + k] + sums[2 * count + k] * sums[2 * count + k] -
                    (ex[s] * ex[s] + ey[s] * ey[s] + ez[s] * ez[s]);
      rest_potential += sums[3 * count + k] * sums[3 * count + k] - phi[s] * phi[s];
    }
    // (a negative sampled remainder, possible with opposing near and far fields: the near part alone)
    field_norm = near_field + std::max(0.0, scale * rest_field);
    potential_norm = near_potential + std::max(0.0, scale * rest_potential);
  } else {
    for (std::size_t s = 0; s < n; ++s) {
      const double fx = ex[s] + far_x[s], fy = ey[s] + far_y[s], fz = ez[s] + far_z[s], fp = phi[s] + far_phi[s];
      field_norm += fx * fx + fy * fy + fz * fz;
      potential_norm += fp * fp;
    }
  }
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t s = sample[k];
    const double dx = ex[s] + far_x[s] - sums[k], dy = ey[s] + far_y[s] - sums[count + k],
                 dz = ez[s] + far_z[s] - sums[2 * count + k], dp = phi[s] + far_phi[s] - sums[3 * count + k];
    field_err += dx * dx + dy * dy + dz * dz;
    potential_err += dp * dp;
  }
  const double e_field = field_norm > 0.0 ? std::sqrt(scale * field_err / field_norm) : 0.0;
  const double e_potential = potential_norm > 0.0 ? std::sqrt(scale * potential_err / potential_norm) : 0.0;
  return with_potential ? std::max(e_field, e_potential) : e_field;
}

FastMultipole::FastMultipole(const FmmParams& params)
    : params_(params), coulomb_constant_(1.0 / (4.0 * units::pi * params.permittivity)) {
  require_positive("FastMultipole", "permittivity", params.permittivity);
  require_accuracy("FastMultipole", params.accuracy);
  if (params.order < 0 || params.order > detail::max_expansion_order)
    throw_out_of_range("FastMultipole", "order", params.order, "0 (from accuracy) or 1 ... 40");
  if (params.opening_angle != 0.0 && !(params.opening_angle > 0.0 && params.opening_angle < 1.0))
    throw_out_of_range("FastMultipole", "opening_angle", params.opening_angle, "0 (from accuracy) or 0 < θ < 1");
  if (params.leaf_size < 0 || params.leaf_size > 4096)
    throw_out_of_range("FastMultipole", "leaf_size", params.leaf_size, "0 (from the order) or 1 ... 4096");
  if (params.error_samples < 0 || params.error_samples > 65536)
    throw_out_of_range("FastMultipole", "error_samples", params.error_samples, "0 (the a-priori rule) ... 65536");
  require_non_negative("FastMultipole", "reuse_distance", params.reuse_distance);
  constant_times_occupancy_ = default_constant_times_occupancy;
  const bool controlled = params.order == 0 && params.error_samples > 0;
  if (controlled) {
    // the expected final order at the typical constant sets θ (shrunk where it would pass
    // default_max_order) and the leaf size; the error control then sets the order
    const double aim = error_aim * params.accuracy;
    theta_ = params.opening_angle > 0.0 ? params.opening_angle : default_opening_angle;
    if (params.opening_angle == 0.0 && order_for(aim, typical_error_constant) > default_max_order)
      theta_ = std::pow(aim / typical_error_constant, 1.0 / default_max_order);
    order_ = order_for(aim, typical_error_constant);
  } else {
    theta_ = params.opening_angle > 0.0 ? params.opening_angle
             : params.order > 0           ? default_opening_angle
                                          : opening_angle_from_accuracy(params.accuracy, params.leaf_size);
    order_ = params.order > 0 ? params.order : order_from_accuracy(params.accuracy, theta_, params.leaf_size);
  }
  // near and far field balanced (benchmarks/README.md, FMM cost): small leaves at low orders
  leaf_size_ = params.leaf_size > 0 ? params.leaf_size : std::clamp(2 * order_ * order_, controlled ? 128 : 64, 512);
  tree_ = std::make_unique<Tree>();
}

FastMultipole::~FastMultipole() = default;

void FastMultipole::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_charge_set("FastMultipole::compute", c, field, potential);
  const std::size_t n = c.position.size();
  if (n > std::size_t(std::numeric_limits<std::uint32_t>::max()))
    throw Error(fmt::format("FastMultipole::compute: {} charges (at most 2^32 − 1)", n));
  if (n == 0) return;
  Tree& t = *tree_;

  // 1. The tree and interaction lists: kept while no charge moved more than reuse_distance.
  bool rebuild = t.n != n || params_.reuse_distance == 0.0;
  if (!rebuild) {
    const double limit2 = params_.reuse_distance * params_.reuse_distance;
    for (std::size_t i = 0; i < n && !rebuild; ++i)
      rebuild = (c.position[i] - t.built_at[i]).squaredNorm() > limit2;
  }
  using Clock = std::chrono::steady_clock;
  auto tick = Clock::now();
  auto lap = [&](double& into) {
    const auto now = Clock::now();
    into = std::chrono::duration<double>(now - tick).count();
    tick = now;
  };
  if (rebuild) {
    // the opening angle and leaf size from the cost model, on the first call and when N has
    // changed twofold since the last choice; else the tree at the chosen ones
    if (chooses_tree() && (chosen_for_ == 0 || n > 2 * chosen_for_ || 2 * n < chosen_for_ || rechoose_)) {
      choose_tree(c);
    } else {
      t.build(c, leaf_size_, params_.reuse_distance);
      t.traverse(theta_);
    }
  }
  lap(stats_.seconds_tree);

  // 2. Charges in tree order, scaled to the root box.
  const bool spheres = !c.radius.empty();
  for (auto* v : {&t.x, &t.y, &t.z, &t.q, &t.r}) v->resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = t.order[s];
    t.x[s] = c.position[i][0] * t.inv_size;
    t.y[s] = c.position[i][1] * t.inv_size;
    t.z[s] = c.position[i][2] * t.inv_size;
    t.q[s] = c.charge[i];
    t.r[s] = spheres ? c.radius[i] * t.inv_size : 0.0;
  }

  // 3. The near field, once: it does not depend on the order.
  t.near_field(spheres, params_.accuracy >= newton_accuracy, !potential.empty());
  lap(stats_.seconds_near);

  // 4. The far field. With the order from the accuracy and error_samples > 0, the order is
  // controlled by the error measured on a sample (FmmParams::error_samples): the first pass at
  // the order predicted from the last controlled call's (order, error), or on the first call a
  // cheap pilot; then, while the sampled error exceeds error_accept × the request, a pass at the
  // order predicted for error_aim × the request from the decay per order measured between the
  // last two passes (the default decay θ^1.5 after one).
  stats_.far_passes = 0;
  stats_.seconds_far = stats_.seconds_sample = 0.0;
  stats_.estimated_error = -1.0;
  const bool controlled = params_.order == 0 && params_.error_samples > 0;
  const double aim = error_aim * params_.accuracy, floor_error = 1e-14;  // below: round-off
  const double default_decay = std::pow(theta_, default_decay_exponent);
  // the order at which an error e at order p falls to `aim` with the given decay per order
  auto predict = [&](int p, double e, double decay) {
    const double steps = std::ceil(std::log(aim / std::max(e, floor_error)) / std::log(decay) - 1e-9);
    return int(std::clamp(p + steps, 1.0, double(detail::max_expansion_order)));
  };
  int p = order_;
  if (controlled) {
    t.sample_exact(std::max(std::size_t(params_.error_samples), min_sample_pairs / n + 1), spheres);
    lap(stats_.seconds_sample);
    p = last_error_ > 0.0 ? predict(last_order_, last_error_, default_decay)
                          : std::max(pilot_min_order, order_for(aim, pilot_error_constant));
  }
  int p_before = 0;
  double e_before = 0.0;
  // the first call's pilot: the far field on the sample's paths only, then always a full pass
  bool pilot = controlled && last_error_ == 0.0;
  for (;;) {
    t.far_field(p, pilot);
    ++stats_.far_passes;
    double seconds = 0.0;
    lap(seconds);
    stats_.seconds_far += seconds;
    if (!controlled) break;
    const double error = t.sampled_error(!potential.empty(), pilot);
    lap(seconds);
    stats_.seconds_sample += seconds;
    stats_.estimated_error = error;
    last_order_ = p, last_error_ = std::max(error, floor_error);
    const bool met = error <= error_accept * params_.accuracy || p == detail::max_expansion_order;
    if (pilot && met) {  // the pilot's order will do: its full pass next
      pilot = false;
      continue;
    }
    pilot = false;
    if (met) break;
    double decay = default_decay;
    if (p_before > 0 && e_before > floor_error && error > floor_error)
      decay = std::clamp(std::pow(error / e_before, 1.0 / (p - p_before)), 0.2, 0.95);
    p_before = p, e_before = error;
    p = std::max(p + 1, predict(p, error, decay));
  }
  order_ = p;
  // The first controlled call at a choice measures the error constant C = error / θ^p; one that
  // differs threefold from the constant the choice assumed makes the next call choose again
  // with it (FastMultipole, "Cost").
  if (controlled && !constant_measured_ && last_error_ > floor_error) {
    constant_measured_ = true;
    const double measured = last_error_ / std::pow(theta_, p) * occupancy_;
    if (measured > 3.0 * constant_times_occupancy_ || 3.0 * measured < constant_times_occupancy_)
      constant_times_occupancy_ = measured, rechoose_ = true;
  }

  // 5. Back to input order and SI: E scales as 1/length², φ as 1/length.
  const double kE = coulomb_constant_ * t.inv_size * t.inv_size, kphi = coulomb_constant_ * t.inv_size;
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = t.order[s];
    field[i] = kE * Vec3(t.ex[s] + t.far_x[s], t.ey[s] + t.far_y[s], t.ez[s] + t.far_z[s]);
    if (!potential.empty()) potential[i] = kphi * (t.phi[s] + t.far_phi[s]);
  }
  stats_.cells = t.cells.size();
  stats_.leaves = t.leaves.size();
  stats_.m2l = t.m2l_source.size();
  stats_.p2p_pairs = 0;
  for (std::uint32_t a : t.leaves)
    for (std::uint32_t l = t.p2p_begin[a]; l < t.p2p_begin[a + 1]; ++l)
      stats_.p2p_pairs += std::size_t(t.cells[a].end - t.cells[a].begin) *
                          (t.cells[t.p2p_source[l]].end - t.cells[t.p2p_source[l]].begin);
  stats_.rebuilt = rebuild;
  const CostEstimate modeled = t.modeled_cost(p);
  stats_.modeled_seconds_near = modeled.near, stats_.modeled_seconds_far = modeled.far;
}

double FastMultipole::modeled_direct_seconds(double pairs) { return seconds_per_direct_pair * pairs; }

double FastMultipole::modeled_seconds(const ChargeSet& c) {
  const std::size_t n = c.position.size();
  if (c.charge.size() != n)
    throw Error(fmt::format("FastMultipole::modeled_seconds: {} positions but {} charges", n, c.charge.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!c.position[i].allFinite())
      throw Error(fmt::format("FastMultipole::modeled_seconds: charge {} has a non-finite position", i));
  if (n == 0) return 0.0;
  Tree& t = *tree_;
  if (chooses_tree()) {
    choose_tree(c);
  } else {
    t.build(c, leaf_size_, params_.reuse_distance);
    t.traverse(theta_);
  }
  const bool controlled = params_.order == 0 && params_.error_samples > 0;
  const double occupancy = double(n) / double(t.leaves.size());
  const int p = controlled ? order_for(error_aim * params_.accuracy, constant_for(constant_times_occupancy_, occupancy))
                           : order_;
  const double sample =
      controlled ? double(std::min(n, std::max(std::size_t(params_.error_samples), min_sample_pairs / n + 1))) : 0.0;
  const double listed = double(t.m2l_source.size() + t.p2p_source.size());
  return t.modeled_cost(p).total() + seconds_per_direct_pair * sample * double(n) +
         seconds_per_tree_charge * double(n) + seconds_per_listed_interaction * listed;
}

// The cost model's choice (FastMultipole, "Cost"): for each candidate leaf size and opening angle
// the estimated time at the order that angle needs (the error constant from the leaves' charges,
// or as measured), on one tree at the smallest leaf size; the cheapest is built with its lists.
// A request finer than every candidate reaches at default_max_order takes the angle that order
// needs.
void FastMultipole::choose_tree(const ChargeSet& c) {
  Tree& t = *tree_;
  const bool controlled = params_.error_samples > 0;
  const double aim = controlled ? error_aim * params_.accuracy : params_.accuracy;
  std::vector<int> leaf_sizes(std::begin(candidate_leaf_sizes), std::end(candidate_leaf_sizes));
  if (params_.leaf_size > 0) leaf_sizes = {params_.leaf_size};
  // one tree at the smallest leaf size serves the estimates for every candidate (a cell of at
  // most `leaf` charges counts as a leaf), then the cheapest is built with its lists
  t.build(c, *std::min_element(leaf_sizes.begin(), leaf_sizes.end()), params_.reuse_distance);
  struct Candidate {
    int leaf;
    double theta;
    int order;
    CostEstimate cost;
  };
  std::vector<Candidate> candidates;
  for (const int leaf : leaf_sizes) {
    const double occupancy = double(c.position.size()) / double(t.cells_and_leaves(std::uint32_t(leaf)).second);
    const double constant = controlled ? constant_for(constant_times_occupancy_, occupancy) : error_constant(leaf);
    std::vector<double> angles;
    if (params_.opening_angle > 0.0) {
      angles = {params_.opening_angle};
    } else {
      for (const double theta : candidate_opening_angles)
        if (std::log(aim / constant) / std::log(theta) <= default_max_order) angles.push_back(theta);
      if (angles.empty()) angles = {std::pow(aim / constant, 1.0 / default_max_order)};
    }
    for (const double theta : angles) candidates.push_back({leaf, theta, order_at(aim, constant, theta), {}});
  }
  // the estimates read the tree only: one candidate per thread
  parallel_dynamic(candidates.size(), [&](std::size_t k) {
    candidates[k].cost = t.estimated_cost(candidates[k].theta, candidates[k].order, std::uint32_t(candidates[k].leaf));
  });
  const Candidate& best = *std::min_element(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.cost.total() < b.cost.total();
  });
  const double best_theta = best.theta;
  const int best_leaf = best.leaf;
  if (best_leaf != *std::min_element(leaf_sizes.begin(), leaf_sizes.end())) t.build(c, best_leaf, params_.reuse_distance);
  // the lists at their estimated size: growing them pair by pair on a first call took five
  // times the traversal (1e6 charges)
  t.m2l_pairs.reserve(std::size_t(1.25 * best.cost.m2l)), t.p2p_pairs.reserve(std::size_t(1.25 * best.cost.p2p));
  t.traverse(best_theta);
  const bool moved = best_theta != theta_ || best_leaf != leaf_size_;
  theta_ = best_theta, leaf_size_ = best_leaf;
  occupancy_ = double(c.position.size()) / double(t.leaves.size());
  // The error history was of another tree: with a measured constant, the order it predicts here
  // stands in for the last pass (one pass when it holds), else the next call pilots again.
  if (moved && rechoose_) {
    last_order_ = order_for(aim, constant_for(constant_times_occupancy_, occupancy_));
    last_error_ = aim;
  } else if (moved) {
    last_order_ = 0, last_error_ = 0.0;
  }
  if (!controlled) order_ = order_from_accuracy(params_.accuracy, theta_, leaf_size_);
  chosen_for_ = c.position.size();
  constant_measured_ = rechoose_;  // a choice from a measured constant is kept
  rechoose_ = false;
}

int FastMultipole::order_for(double error, double constant) const { return order_at(error, constant, theta_); }

}  // namespace clog::electrostatics
