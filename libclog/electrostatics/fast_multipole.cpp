#include "clog/electrostatics/fast_multipole.hpp"

#include <algorithm>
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
/// 1.1× faster than the direct O(p⁴) contraction at order 10, 2.2× at 23, 3× at 31.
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
  std::vector<std::uint8_t> m2l_order;  // order of each M2L (aligned with m2l_source)
  struct M2lPair {
    std::uint32_t target, source;
    std::uint8_t order;
  };
  std::vector<M2lPair> m2l_pairs, m2l_sorted;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> p2p_pairs;
  int max_order = 1;
  double log_error = 0.0;  // ln θ^p: an M2L with (R_A + R_B)/d = ρ gets order ⌈ln θ^p / ln ρ⌉ ≤ p
  // near field: leaf pairs a ≤ b (each unordered pair once, evaluated mutually), their cost
  // prefix sums (charges_a × charges_b) and per-thread sums (4 n per thread)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> near_pairs;
  std::vector<double> near_cost, thread_sums;
  std::vector<std::uint32_t> scratch_counts, scratch_fill;  // counting-sort scratch

  void build(const ChargeSet& c, int leaf_size, double reuse_distance);
  void traverse(double theta, int p);
  void interact(std::uint32_t a, std::uint32_t b, double theta);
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

// Dual tree traversal (Dehnen 2002, Sec. 3.2): one-sided, every ordered pair of cells exactly once.
void FastMultipole::Tree::interact(std::uint32_t a, std::uint32_t b, double theta) {
  const Cell& A = cells[a];
  const Cell& B = cells[b];
  if (a == b) {
    if (A.leaf()) {
      p2p_pairs.emplace_back(a, a);
      return;
    }
    for (std::uint32_t i = A.child; i < A.child + A.children; ++i)
      for (std::uint32_t j = A.child; j < A.child + A.children; ++j) interact(i, j, theta);
    return;
  }
  const double dx = A.center[0] - B.center[0], dy = A.center[1] - B.center[1], dz = A.center[2] - B.center[2];
  const double sum = A.radius + B.radius;
  if (sum * sum < theta * theta * (dx * dx + dy * dy + dz * dz)) {  // acceptance criterion
    // the order this pair needs: ρ^{p'} ≤ θ^p (adaptive order; the error bound of the
    // acceptance criterion is kept, at lower cost for well-separated pairs)
    const double rho = std::sqrt(sum * sum / (dx * dx + dy * dy + dz * dz));
    const int p_pair = rho > 0.0 ? int(std::ceil(log_error / std::log(rho) - 1e-9)) : 1;
    m2l_pairs.push_back({a, b, std::uint8_t(std::clamp(p_pair, 1, max_order))});
    return;
  }
  if (A.leaf() && B.leaf()) {
    p2p_pairs.emplace_back(a, b);
    return;
  }
  if (B.leaf() || (!A.leaf() && A.radius >= B.radius)) {
    for (std::uint32_t i = A.child; i < A.child + A.children; ++i) interact(i, b, theta);
  } else {
    for (std::uint32_t j = B.child; j < B.child + B.children; ++j) interact(a, j, theta);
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

void FastMultipole::Tree::traverse(double theta, int p) {
  max_order = p;
  log_error = p * std::log(theta);
  m2l_pairs.clear();
  p2p_pairs.clear();
  interact(0, 0, theta);
  near_pairs.clear();
  near_cost.assign(1, 0.0);
  for (const auto& [a, b] : p2p_pairs)  // the traversal is symmetric: (a, b) and (b, a) both occur
    if (a <= b) {
      near_pairs.emplace_back(a, b);
      near_cost.push_back(near_cost.back() + double(cells[a].end - cells[a].begin) * (cells[b].end - cells[b].begin));
    }
  // M2L lists per target, each sorted by order (counting sorts: by order, then stably by target),
  // so that a batch of eight sources shares nearly the same order
  {
    std::vector<std::uint32_t>& by_order = scratch_counts;
    by_order.assign(std::size_t(max_order) + 2, 0);
    for (const M2lPair& m : m2l_pairs) ++by_order[m.order + 1u];
    for (std::size_t k = 1; k < by_order.size(); ++k) by_order[k] += by_order[k - 1];
    m2l_sorted.resize(m2l_pairs.size());
    for (const M2lPair& m : m2l_pairs) m2l_sorted[by_order[m.order]++] = m;
    m2l_begin.assign(cells.size() + 1, 0);
    for (const M2lPair& m : m2l_sorted) ++m2l_begin[m.target + 1];
    for (std::size_t k = 0; k < cells.size(); ++k) m2l_begin[k + 1] += m2l_begin[k];
    m2l_source.resize(m2l_sorted.size());
    m2l_order.resize(m2l_sorted.size());
    std::vector<std::uint32_t>& fill = scratch_fill;
    fill.assign(m2l_begin.begin(), m2l_begin.end() - 1);
    for (const M2lPair& m : m2l_sorted) {
      m2l_source[fill[m.target]] = m.source;
      m2l_order[fill[m.target]++] = m.order;
    }
  }
  to_csr(p2p_pairs, cells.size(), p2p_begin, p2p_source);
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
  require_non_negative("FastMultipole", "reuse_distance", params.reuse_distance);
  theta_ = params.opening_angle > 0.0 ? params.opening_angle
           : params.order > 0           ? default_opening_angle
                                        : opening_angle_from_accuracy(params.accuracy, params.leaf_size);
  order_ = params.order > 0 ? params.order : order_from_accuracy(params.accuracy, theta_, params.leaf_size);
  leaf_size_ = params.leaf_size > 0 ? params.leaf_size : std::clamp(2 * order_ * order_, 64, 512);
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
  const int p = order_;
  const std::size_t ne = expansion_size(p);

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
    t.build(c, leaf_size_, params_.reuse_distance);
    t.traverse(theta_, p);
  }
  const std::size_t n_cells = t.cells.size();
  lap(stats_.seconds_tree);

  // 2. Charges in tree order, scaled to the root box.
  const bool spheres = !c.radius.empty();
  for (auto* v : {&t.x, &t.y, &t.z, &t.q, &t.r, &t.ex, &t.ey, &t.ez, &t.phi}) v->resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = t.order[s];
    t.x[s] = c.position[i][0] * t.inv_size;
    t.y[s] = c.position[i][1] * t.inv_size;
    t.z[s] = c.position[i][2] * t.inv_size;
    t.q[s] = c.charge[i];
    t.r[s] = spheres ? c.radius[i] * t.inv_size : 0.0;
  }
  // (each cell's expansions are zeroed by the thread that first writes them, not here)
  for (auto* v : {&t.m_re, &t.m_im, &t.l_re, &t.l_im}) v->resize(n_cells * ne);

  // 3. Upward pass: P2M in the leaves, M2M level by level from the finest.
  const std::size_t levels = t.level_begin.size() - 1;
  for (std::size_t lev = levels; lev-- > 0;) {
    const std::uint32_t lo = t.level_begin[lev], hi = t.level_begin[lev + 1];
    parallel_dynamic(hi - lo, [&](std::size_t k) {
      const Cell& cell = t.cells[lo + k];
      double* mr = &t.m_re[(lo + k) * ne];
      double* mi = &t.m_im[(lo + k) * ne];
      std::fill_n(mr, ne, 0.0), std::fill_n(mi, ne, 0.0);
      if (cell.leaf()) {
        detail::p2m(&t.x[cell.begin], &t.y[cell.begin], &t.z[cell.begin], &t.q[cell.begin],
                    cell.end - cell.begin, cell.center, 1.0 / cell.half, p, mr, mi);
      } else {
        const double* child_re[8];
        const double* child_im[8];
        double shift[8][3];
        for (int w = 0; w < cell.children; ++w) {
          const std::uint32_t ch = cell.child + std::uint32_t(w);
          child_re[w] = &t.m_re[ch * ne], child_im[w] = &t.m_im[ch * ne];
          for (int a = 0; a < 3; ++a) shift[w][a] = (t.cells[ch].center[a] - cell.center[a]) / cell.half;
        }
        detail::m2m(child_re, child_im, shift, 0.5, cell.children, p, mr, mi);  // h_child = h / 2
      }
      detail::fill_negative(p, mr, mi);
    });
  }

  lap(stats_.seconds_upward);

  // 4. M2L from the interaction lists, eight sources at a time: by rotation to the z axis
  // (O(p³)) from order rotation_min_order up, directly (O(p⁴)) below; the rotated batches of a
  // target share one lane accumulator, summed once at the end of its list.
  parallel_dynamic(n_cells, [&](std::size_t a) {
    const Cell& A = t.cells[a];
    constexpr int W = detail::m2l_lanes;
    const double* src_re[W];
    const double* src_im[W];
    double d[W][3], ratio[W];
    double* l_re = &t.l_re[a * ne];
    double* l_im = &t.l_im[a * ne];
    std::fill_n(l_re, ne, 0.0), std::fill_n(l_im, ne, 0.0);
    const std::uint32_t begin = t.m2l_begin[a], end = t.m2l_begin[a + 1];
    if (begin == end) return;
    const int p_target = t.m2l_order[end - 1];  // the list is sorted by order
    thread_local std::vector<double> acc;
    bool rotated = false;
    for (std::uint32_t k0 = begin; k0 < end; k0 += W) {
      const int count = int(std::min<std::uint32_t>(W, end - k0));
      for (int w = 0; w < count; ++w) {
        const std::uint32_t b = t.m2l_source[k0 + std::uint32_t(w)];
        const Cell& B = t.cells[b];
        src_re[w] = &t.m_re[b * ne], src_im[w] = &t.m_im[b * ne];
        for (int axis = 0; axis < 3; ++axis) d[w][axis] = (A.center[axis] - B.center[axis]) / A.half;
        ratio[w] = B.half / A.half;
      }
      const int p_batch = t.m2l_order[k0 + std::uint32_t(count - 1)];  // the batch's largest
      if (p_batch >= rotation_min_order) {
        if (!rotated) acc.assign(expansion_size(p_target) * W, 0.0), rotated = true;
        detail::m2l_rotated_batch(src_re, src_im, d, ratio, count, p_batch, acc.data());
      } else {
        detail::m2l_batch(src_re, src_im, d, ratio, count, p_batch, l_re, l_im);
      }
    }
    if (rotated) detail::m2l_rotated_finish(acc.data(), p_target, l_re, l_im);
  });

  lap(stats_.seconds_m2l);

  // 5. Downward pass, level by level from the root: a cell's local expansion is complete (its
  // own M2L and its parent's L2L), so it is pushed to its children.
  for (std::size_t lev = 0; lev < levels; ++lev) {
    const std::uint32_t lo = t.level_begin[lev], hi = t.level_begin[lev + 1];
    parallel_dynamic(hi - lo, [&](std::size_t k) {
      const std::size_t ci = lo + k;
      const Cell& cell = t.cells[ci];
      detail::fill_negative(p, &t.l_re[ci * ne], &t.l_im[ci * ne]);
      if (cell.leaf()) return;
      double* child_re[8];
      double* child_im[8];
      double shift[8][3];
      for (int w = 0; w < cell.children; ++w) {
        const std::uint32_t ch = cell.child + std::uint32_t(w);
        child_re[w] = &t.l_re[ch * ne], child_im[w] = &t.l_im[ch * ne];
        for (int a = 0; a < 3; ++a) shift[w][a] = (t.cells[ch].center[a] - cell.center[a]) / cell.half;
      }
      detail::l2l(&t.l_re[ci * ne], &t.l_im[ci * ne], shift, 0.5, cell.children, p, child_re, child_im);
    });
  }

  // 6. The leaves: L2P, then the near field P2P, each pair of leaves once (mutual kernel; a
  // leaf with itself one-sided). Threads take contiguous, equal-cost runs of the pair list and
  // sum into their own buffers (deterministic for a given thread count).
  std::fill(t.ex.begin(), t.ex.end(), 0.0);
  std::fill(t.ey.begin(), t.ey.end(), 0.0);
  std::fill(t.ez.begin(), t.ez.end(), 0.0);
  std::fill(t.phi.begin(), t.phi.end(), 0.0);
  parallel_dynamic(t.leaves.size(), [&](std::size_t k) {
    const std::uint32_t a = t.leaves[k];
    const Cell& A = t.cells[a];
    const std::size_t b0 = A.begin, nt = A.end - A.begin;
    detail::l2p(&t.l_re[a * ne], &t.l_im[a * ne], A.center, 1.0 / A.half, p, &t.x[b0], &t.y[b0], &t.z[b0], nt,
                &t.ex[b0], &t.ey[b0], &t.ez[b0], &t.phi[b0]);
  });
  lap(stats_.seconds_l2p);
  // Thread 0 adds to the L2P sums directly, the others to their own buffers, summed after.
  const int threads = thread_count(t.near_pairs.size(), 16);
  t.thread_sums.assign(std::size_t(threads - 1) * 4 * n, 0.0);
  const bool newton = params_.accuracy >= newton_accuracy;
  parallel_region(threads, [&](int th, int nth) {
    const double total = t.near_cost.back();
    const auto first = std::size_t(std::lower_bound(t.near_cost.begin(), t.near_cost.end() - 1, total * th / nth) - t.near_cost.begin());
    const auto last = std::size_t(std::lower_bound(t.near_cost.begin(), t.near_cost.end() - 1, total * (th + 1) / nth) - t.near_cost.begin());
    double* sums = th == 0 ? nullptr : &t.thread_sums[std::size_t(th - 1) * 4 * n];
    double* sx = th == 0 ? t.ex.data() : sums;
    double* sy = th == 0 ? t.ey.data() : sums + n;
    double* sz = th == 0 ? t.ez.data() : sums + 2 * n;
    double* sp = th == 0 ? t.phi.data() : sums + 3 * n;
    for (std::size_t k = first; k < (th + 1 == nth ? t.near_pairs.size() : last); ++k) {
      const auto [a, b] = t.near_pairs[k];
      const Cell& A = t.cells[a];
      const Cell& B = t.cells[b];
      const std::size_t a0 = A.begin, s0 = B.begin;
      const detail::TargetArrays targets{&t.x[a0], &t.y[a0], &t.z[a0], spheres ? &t.r[a0] : nullptr,
                                         sx + a0, sy + a0, sz + a0, sp + a0};
      const detail::SourceArrays sources{&t.x[s0], &t.y[s0], &t.z[s0], &t.q[s0], spheres ? &t.r[s0] : nullptr};
      if (a == b)
        detail::p2p(targets, A.end - A.begin, sources, B.end - B.begin, 0);
      else
        detail::p2p_mutual(targets, &t.q[a0], A.end - A.begin, sources,
                           {sx + s0, sy + s0, sz + s0, sp + s0}, B.end - B.begin, newton);
    }
  });
  for (int th = 1; th < threads; ++th) {
    const double* sums = &t.thread_sums[std::size_t(th - 1) * 4 * n];
    for (std::size_t s = 0; s < n; ++s) {
      t.ex[s] += sums[s], t.ey[s] += sums[n + s], t.ez[s] += sums[2 * n + s], t.phi[s] += sums[3 * n + s];
    }
  }
  lap(stats_.seconds_near);

  // 7. Back to input order and SI: E scales as 1/length², φ as 1/length.
  const double kE = coulomb_constant_ * t.inv_size * t.inv_size, kphi = coulomb_constant_ * t.inv_size;
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = t.order[s];
    field[i] = kE * Vec3(t.ex[s], t.ey[s], t.ez[s]);
    if (!potential.empty()) potential[i] = kphi * t.phi[s];
  }
  stats_.cells = n_cells;
  stats_.leaves = t.leaves.size();
  stats_.m2l = t.m2l_source.size();
  stats_.p2p_pairs = 0;
  for (std::uint32_t a : t.leaves)
    for (std::uint32_t l = t.p2p_begin[a]; l < t.p2p_begin[a + 1]; ++l)
      stats_.p2p_pairs += std::size_t(t.cells[a].end - t.cells[a].begin) *
                          (t.cells[t.p2p_source[l]].end - t.cells[t.p2p_source[l]].begin);
  stats_.rebuilt = rebuild;
}

}  // namespace clog::electrostatics
