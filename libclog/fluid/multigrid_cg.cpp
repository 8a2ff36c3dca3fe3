#include "clog/fluid/multigrid_cg.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"

namespace clog::fluid {
namespace {

constexpr double kJacobiDamping = 0.8;  // damped Jacobi, the usual 4/5 for 7-point stencils in 3-D
constexpr std::size_t kParallelCells = 32768;  // below this, grid loops run on one thread

std::size_t volume(const Index3& n) {
  return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(n[2]);
}

Index3 face_extent(const CellOperator& op, int a) {
  Index3 f = op.cells;
  if (!op.periodic[a]) f[a] += 1;
  return f;
}

std::size_t linear(const Index3& n, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(n[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k));
}

/// The couplings of the nodes of row (j, k) — kx[i] on the low x face of node i, the y and z faces
/// below and above the row — and its neighbour rows (−1 beyond the end of a bounded axis).
struct RowCouplings {
  const double *kx, *ky_lo, *ky_hi, *kz_lo, *kz_hi;
  int jm, jp, km, kp;
};

RowCouplings row_couplings(const CellOperator& op, int j, int k) {
  const int ny = op.cells[1], nz = op.cells[2];
  const Index3 fx = face_extent(op, 0), fy = face_extent(op, 1), fz = face_extent(op, 2);
  RowCouplings c;
  c.kx = op.face_coupling[0].data() + linear(fx, 0, j, k);
  c.ky_lo = op.face_coupling[1].data() + linear(fy, 0, j, k);
  c.ky_hi = op.face_coupling[1].data() + linear(fy, 0, op.periodic[1] ? (j + 1) % ny : j + 1, k);
  c.kz_lo = op.face_coupling[2].data() + linear(fz, 0, j, k);
  c.kz_hi = op.face_coupling[2].data() + linear(fz, 0, j, op.periodic[2] ? (k + 1) % nz : k + 1);
  c.jm = j > 0 ? j - 1 : (op.periodic[1] ? ny - 1 : -1);
  c.jp = j < ny - 1 ? j + 1 : (op.periodic[1] ? 0 : -1);
  c.km = k > 0 ? k - 1 : (op.periodic[2] ? nz - 1 : -1);
  c.kp = k < nz - 1 ? k + 1 : (op.periodic[2] ? 0 : -1);
  return c;
}

/// y = A x on the interior nodes 1 … nx−2 of a row whose four y and z neighbour rows exist; an
/// inactive node (diag 0) keeps y = x. The pointers never alias (restrict), so it vectorises.
void interior_row(int nx, const double* __restrict diag, const double* __restrict xc, const double* __restrict kx,
                  const double* __restrict ky_lo, const double* __restrict ky_hi, const double* __restrict kz_lo,
                  const double* __restrict kz_hi, const double* __restrict xjm, const double* __restrict xjp,
                  const double* __restrict xkm, const double* __restrict xkp, double* __restrict yc) {
  for (int i = 1; i < nx - 1; ++i) {
    double v = diag[i] * xc[i];
    v -= kx[i] * xc[i - 1] + kx[i + 1] * xc[i + 1];
    v -= ky_lo[i] * xjm[i];
    v -= ky_hi[i] * xjp[i];
    v -= kz_lo[i] * xkm[i];
    v -= kz_hi[i] * xkp[i];
    yc[i] = diag[i] == 0.0 ? xc[i] : v;
  }
}

/// fn(j, k) for every row (fixed j, k) of a box of n cells, the rows in parallel when the work
/// spans more than kParallelCells cells (`work`: the box's, or the finer grid's a row reads).
template <class Fn>
void parallel_rows(const Index3& n, std::size_t work, Fn&& fn) {
  const auto ny = static_cast<std::size_t>(n[1]);
  const std::size_t rows = ny * static_cast<std::size_t>(n[2]);
  parallel_for(rows, work > kParallelCells ? 0 : rows + 1,
               [&](std::size_t row) { fn(static_cast<int>(row % ny), static_cast<int>(row / ny)); });
}

/// coarse = Pᵀ fine for the piecewise-constant prolongation: each coarse node the sum of its
/// children (shift[a] = 1 where axis a was halved). Coarse rows in parallel on a large fine level;
/// every coarse node adds its children in the order of a serial sweep over the fine grid.
void restrict_sum(const Index3& nf, const Index3& nc, const std::array<int, 3>& shift, const double* fine,
                  double* coarse) {
  parallel_rows(nc, volume(nf), [&](int jc, int kc) {
    double* coarse_row = coarse + linear(nc, 0, jc, kc);
    std::fill(coarse_row, coarse_row + nc[0], 0.0);
    for (int k = kc << shift[2]; k < std::min(nf[2], (kc + 1) << shift[2]); ++k)
      for (int j = jc << shift[1]; j < std::min(nf[1], (jc + 1) << shift[1]); ++j) {
        const double* fine_row = fine + linear(nf, 0, j, k);
        for (int i = 0; i < nf[0]; ++i) coarse_row[i >> shift[0]] += fine_row[i];
      }
  });
}

/// The grid n seen along axis a as (inner, along, outer): node = u + inner (i + along w).
struct AxisView {
  std::size_t inner, along, outer;
};
AxisView axis_view(const Index3& n, int a) {
  const auto n0 = static_cast<std::size_t>(n[0]), n1 = static_cast<std::size_t>(n[1]),
             n2 = static_cast<std::size_t>(n[2]);
  if (a == 0) return {1, n0, n1 * n2};
  if (a == 1) return {n0, n1, n2};
  return {n0 * n1, n2, 1};
}

/// The interpolation along x of one row, fine = P_0 coarse (parent and neighbour per index).
void interpolate_row_x(std::size_t nf0, const int* parent, const int* neighbor,
                       const double* __restrict pw, const double* __restrict nw,
                       const double* __restrict coarse, double* __restrict fine) {
  for (std::size_t i = 0; i < nf0; ++i) {
    const int q = neighbor[i] >= 0 ? neighbor[i] : parent[i];
    fine[i] = pw[i] * coarse[parent[i]] + nw[i] * coarse[q];
  }
}

/// The restriction along x of one row, coarse = P_0ᵀ fine: coarse node q gathers from fine 2q − 1
/// (as its neighbour), 2q and 2q + 1 (its children) and 2q + 2 (as its neighbour); the ends of the
/// row (wrapped, single children) through the general list of sources.
void restrict_row_x(std::size_t nf0, std::size_t nc0, const int* parent, const int* neighbor,
                    const std::array<int, 4>* sources, const double* __restrict pw,
                    const double* __restrict nw, const double* __restrict fine,
                    double* __restrict coarse) {
  const auto general = [&](std::size_t q) {
    double sum = 0.0;
    for (int i : sources[q]) {
      if (i < 0) break;
      const auto ui = static_cast<std::size_t>(i);
      sum += ((parent[ui] == static_cast<int>(q) ? pw[ui] : 0.0) +
              (neighbor[ui] == static_cast<int>(q) ? nw[ui] : 0.0)) *
             fine[ui];
    }
    coarse[q] = sum;
  };
  const std::size_t interior_end = nf0 >= 4 ? std::min(nc0, (nf0 - 1) / 2) : 0;  // 2q + 2 < nf0
  if (interior_end < 2) {
    for (std::size_t q = 0; q < nc0; ++q) general(q);
    return;
  }
  general(0);
  for (std::size_t q = 1; q < interior_end; ++q)
    coarse[q] = nw[2 * q - 1] * fine[2 * q - 1] + pw[2 * q] * fine[2 * q] +
                pw[2 * q + 1] * fine[2 * q + 1] + nw[2 * q + 2] * fine[2 * q + 2];
  for (std::size_t q = interior_end; q < nc0; ++q) general(q);
}

/// One pass of linear interpolation along axis a, fine = P_a coarse (multigrid_cg.hpp,
/// interpolating): along x within each row, along y and z row by row (whole rows of weights,
/// vectorised). `work`: the level's cell count, which decides the threading of all its passes.
void interpolate_along(int a, const Index3& nf, const Index3& nc, const std::vector<int>& parent,
                       const std::vector<int>& neighbor, const double* wp, const double* wn,
                       const double* coarse, double* fine, std::size_t work) {
  const AxisView f = axis_view(nf, a), c = axis_view(nc, a);
  const std::size_t serial = work > kParallelCells ? 0 : std::size_t(-1);
  if (a == 0) {
    parallel_for(f.outer, serial, [&](std::size_t w) {
      interpolate_row_x(f.along, parent.data(), neighbor.data(), wp + f.along * w, wn + f.along * w,
                        coarse + c.along * w, fine + f.along * w);
    });
    return;
  }
  parallel_for(f.outer * f.along, serial, [&](std::size_t line) {
    const std::size_t w = line / f.along, i = line % f.along;
    const std::size_t p = static_cast<std::size_t>(parent[i]);
    const std::size_t q = neighbor[i] >= 0 ? static_cast<std::size_t>(neighbor[i]) : p;
    const std::size_t fo = f.inner * (i + f.along * w);
    const double* __restrict cp = coarse + c.inner * (p + c.along * w);
    const double* __restrict cq = coarse + c.inner * (q + c.along * w);
    const double* __restrict pw = wp + fo;
    const double* __restrict nw = wn + fo;
    double* __restrict out = fine + fo;
    for (std::size_t u = 0; u < f.inner; ++u) out[u] = pw[u] * cp[u] + nw[u] * cq[u];
  });
}

/// One pass of the transposed interpolation along axis a, coarse = P_aᵀ fine: each coarse node
/// gathers from the fine nodes whose parent or neighbour it is (`sources`).
void restrict_along(int a, const Index3& nf, const Index3& nc, const std::vector<int>& parent,
                    const std::vector<int>& neighbor,
                    const std::vector<std::array<int, 4>>& sources, const double* wp,
                    const double* wn, const double* fine, double* coarse, std::size_t work) {
  const AxisView f = axis_view(nf, a), c = axis_view(nc, a);
  const std::size_t serial = work > kParallelCells ? 0 : std::size_t(-1);
  if (a == 0) {
    parallel_for(f.outer, serial, [&](std::size_t w) {
      restrict_row_x(f.along, c.along, parent.data(), neighbor.data(), sources.data(),
                     wp + f.along * w, wn + f.along * w, fine + f.along * w, coarse + c.along * w);
    });
    return;
  }
  parallel_for(c.outer * c.along, serial, [&](std::size_t line) {
    const std::size_t w = line / c.along, q = line % c.along;
    double* __restrict out = coarse + c.inner * (q + c.along * w);
    std::fill(out, out + c.inner, 0.0);
    for (int i : sources[q]) {
      if (i < 0) break;
      const auto ui = static_cast<std::size_t>(i);
      const double as_parent = parent[ui] == static_cast<int>(q) ? 1.0 : 0.0;
      const double as_neighbor = neighbor[ui] == static_cast<int>(q) ? 1.0 : 0.0;
      const std::size_t fo = f.inner * (ui + f.along * w);
      const double* __restrict pw = wp + fo;
      const double* __restrict nw = wn + fo;
      const double* __restrict in = fine + fo;
      for (std::size_t u = 0; u < f.inner; ++u)
        out[u] += (as_parent * pw[u] + as_neighbor * nw[u]) * in[u];
    }
  });
}

double dot(std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  const long n = static_cast<long>(a.size());
  if (thread_count(a.size(), kParallelCells) == 1) {  // no OpenMP region at all for small grids
    for (long i = 0; i < n; ++i) s += a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)];
    return s;
  }
#pragma omp parallel for reduction(+ : s) schedule(static)
  for (long i = 0; i < n; ++i) s += a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)];
  return s;
}

}  // namespace

MultigridCG::MultigridCG(CellOperator finest, Settings settings) : settings_(settings) {
  require_positive("MultigridCG", "tolerance", settings.tolerance);
  require_in_range("MultigridCG", "coarse_correction", settings.coarse_correction, 0.5, 2.0);
  if (settings.smoothing_sweeps < 1)
    throw_out_of_range("MultigridCG", "smoothing_sweeps", settings.smoothing_sweeps, ">= 1");
  if (settings.max_iterations < 1)
    throw_out_of_range("MultigridCG", "max_iterations", settings.max_iterations, ">= 1");
  const std::size_t n0 = volume(finest.cells);
  for (int a = 0; a < 3; ++a) {
    if (finest.face_coupling[a].size() != volume(face_extent(finest, a)))
      throw Error(fmt::format("MultigridCG: face_coupling[{}] has {} entries, expected {}", a,
                              finest.face_coupling[a].size(), volume(face_extent(finest, a))));
    for (double k : finest.face_coupling[a])
      if (!(k >= 0.0) || !std::isfinite(k)) throw_out_of_range("MultigridCG", "face_coupling", k, "[0, inf)");
  }
  if (finest.extra_diagonal.empty()) finest.extra_diagonal.assign(n0, 0.0);
  if (finest.extra_diagonal.size() != n0)
    throw Error(fmt::format("MultigridCG: extra_diagonal has {} entries, expected {}", finest.extra_diagonal.size(), n0));
  singular_ = true;
  for (double e : finest.extra_diagonal) {
    if (!(e >= 0.0) || !std::isfinite(e)) throw_out_of_range("MultigridCG", "extra_diagonal", e, "[0, inf)");
    if (e > 0.0) singular_ = false;
  }
  levels_.emplace_back();
  levels_.back().op = std::move(finest);
  for (;;) {
    Level& fine = levels_.back();
    const CellOperator& op = fine.op;
    bool any = false;
    for (int a = 0; a < 3; ++a) {
      fine.coarsened[a] = op.cells[a] >= 3;  // pairs of nodes; an odd count leaves one single
      any = any || fine.coarsened[a];
    }
    if (!any || volume(op.cells) <= settings.coarsest_cells) break;
    // Aggregation: the Galerkin operator of piecewise-constant prolongation P, A_c = Pᵀ A P, whose
    // face couplings and extra diagonal are the sums of the fine ones over each coarse face or
    // node. Interpolating: the operator rediscretised on the coarse grid, K_c = β A_c / d_c, the
    // children's sum over the halving m_a of the distance (the children's areas add up to A_c).
    const bool rediscretise = settings.coarse_space == CoarseSpace::interpolating;
    CellOperator coarse;
    coarse.periodic = op.periodic;
    for (int a = 0; a < 3; ++a) coarse.cells[a] = fine.coarsened[a] ? (op.cells[a] + 1) / 2 : op.cells[a];
    for (int a = 0; a < 3; ++a) {
      const Index3 fa = face_extent(op, a), cfe = face_extent(coarse, a);
      const std::array<Index3, 3> fe{face_extent(op, 0), face_extent(op, 1), face_extent(op, 2)};
      coarse.face_coupling[a].assign(volume(cfe), 0.0);
      for (int k = 0; k < cfe[2]; ++k)
        for (int j = 0; j < cfe[1]; ++j)
          for (int i = 0; i < cfe[0]; ++i) {
            const Index3 ic{i, j, k};
            Index3 lo, count;
            for (int b = 0; b < 3; ++b) {
              const int m = fine.coarsened[b] ? 2 : 1;
              lo[b] = ic[b] * m;
              // Along a: the fine face at the same place (the last one of a bounded odd axis is
              // the boundary face n); across: the two children, or one at an odd end.
              if (b == a) {
                lo[b] = std::min(lo[b], fe[a][a] - 1);
                count[b] = 1;
              } else {
                count[b] = std::min(m, op.cells[b] - lo[b]);
              }
            }
            double sum = 0.0;
            for (int dz = 0; dz < count[2]; ++dz)
              for (int dy = 0; dy < count[1]; ++dy)
                for (int dx = 0; dx < count[0]; ++dx)
                  sum += op.face_coupling[a][linear(fa, lo[0] + dx, lo[1] + dy, lo[2] + dz)];
            coarse.face_coupling[a][linear(cfe, i, j, k)] =
                rediscretise && fine.coarsened[a] ? 0.5 * sum : sum;
          }
    }
    coarse.extra_diagonal.assign(volume(coarse.cells), 0.0);
    Level next;
    next.op = std::move(coarse);
    const std::size_t n = volume(next.op.cells);
    next.x.assign(n, 0.0);
    next.b.assign(n, 0.0);
    next.r.assign(n, 0.0);
    levels_.push_back(std::move(next));
  }
  levels_[0].r.assign(n0, 0.0);
  r_.assign(n0, 0.0);
  z_.assign(n0, 0.0);
  p_.assign(n0, 0.0);
  q_.assign(n0, 0.0);
  fine_work_.assign(n0, 0.0);
  compute_diagonals();
  if (settings.coarse_space == CoarseSpace::interpolating)
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) build_transfer(l);
}

void MultigridCG::build_transfer(std::size_t l) {
  // The prolongation is P = P_0 P_1 P_2 (pass a interpolates along axis a from dims[a + 1] to
  // dims[a]), the restriction Pᵀ = P_2ᵀ P_1ᵀ P_0ᵀ, so the V-cycle stays symmetric. A node of an
  // intermediate grid is active when one of its children is; the weights depend on activity only,
  // which set_extra_diagonal keeps.
  Level& level = levels_[l];
  Transfer& t = level.transfer;
  const Index3 nc = levels_[l + 1].op.cells;
  t.dims[0] = level.op.cells;
  std::vector<char> active(volume(t.dims[0]));
  for (std::size_t c = 0; c < active.size(); ++c) active[c] = level.diag[c] > 0.0;
  std::size_t stage_size = 0;
  for (int a = 0; a < 3; ++a) {
    const Index3 fine = t.dims[static_cast<std::size_t>(a)];
    Index3 coarse = fine;
    coarse[a] = nc[a];
    t.dims[static_cast<std::size_t>(a) + 1] = coarse;
    if (!level.coarsened[a]) continue;
    const auto sa = static_cast<std::size_t>(a);
    const int nf = fine[a], ncoarse = coarse[a];
    const bool periodic = level.op.periodic[a];
    // Along the axis, fine node i's centre lies a quarter of a coarse cell from its parent's, i/2,
    // towards the coarse node on its side (i/2 − 1 for even i, i/2 + 1 for odd i): weights 3/4 and
    // 1/4. A parent with one child (the last of an odd count) has it at its centre: weight 1.
    t.parent[sa].resize(static_cast<std::size_t>(nf));
    t.neighbor[sa].resize(static_cast<std::size_t>(nf));
    for (int i = 0; i < nf; ++i) {
      const int p = i >> 1;
      int q = i % 2 == 0 ? p - 1 : p + 1;
      if (periodic) q = (q + ncoarse) % ncoarse;
      const bool single = 2 * p + 1 >= nf;
      if (single || q < 0 || q >= ncoarse || q == p) q = -1;
      t.parent[sa][static_cast<std::size_t>(i)] = p;
      t.neighbor[sa][static_cast<std::size_t>(i)] = q;
    }
    t.sources[sa].assign(static_cast<std::size_t>(ncoarse), {-1, -1, -1, -1});
    for (int i = 0; i < nf; ++i)
      for (int q : {t.parent[sa][static_cast<std::size_t>(i)], t.neighbor[sa][static_cast<std::size_t>(i)]}) {
        if (q < 0) continue;
        auto& s = t.sources[sa][static_cast<std::size_t>(q)];
        if (std::find(s.begin(), s.end(), i) == s.end()) *std::find(s.begin(), s.end(), -1) = i;
      }
    // Activity of the coarser grid, then the weights of the finer one's nodes.
    std::vector<char> coarse_active(volume(coarse), 0);
    for (int k = 0; k < fine[2]; ++k)
      for (int j = 0; j < fine[1]; ++j)
        for (int i = 0; i < fine[0]; ++i) {
          if (!active[linear(fine, i, j, k)]) continue;
          Index3 c{i, j, k};
          c[a] >>= 1;
          coarse_active[linear(coarse, c[0], c[1], c[2])] = 1;
        }
    t.parent_weight[sa].assign(volume(fine), 0.0);
    t.neighbor_weight[sa].assign(volume(fine), 0.0);
    for (int k = 0; k < fine[2]; ++k)
      for (int j = 0; j < fine[1]; ++j)
        for (int i = 0; i < fine[0]; ++i) {
          const std::size_t f = linear(fine, i, j, k);
          if (!active[f]) continue;
          Index3 c{i, j, k};
          const int q = t.neighbor[sa][static_cast<std::size_t>(c[a])];
          c[a] = q;
          const double w = q >= 0 && coarse_active[linear(coarse, c[0], c[1], c[2])] ? 0.25 : 0.0;
          t.neighbor_weight[sa][f] = w;
          t.parent_weight[sa][f] = 1.0 - w;
        }
    active = std::move(coarse_active);
    if (a < 2) stage_size = std::max(stage_size, volume(coarse));
  }
  for (auto& s : t.stage) s.assign(stage_size, 0.0);
  t.first_axis = level.coarsened[0] ? 0 : level.coarsened[1] ? 1 : 2;
  t.last_axis = level.coarsened[2] ? 2 : level.coarsened[1] ? 1 : 0;
}

void MultigridCG::set_extra_diagonal(std::span<const double> extra) {
  Level& fine = levels_[0];
  if (extra.size() != fine.op.extra_diagonal.size())
    throw Error(fmt::format("MultigridCG::set_extra_diagonal: {} entries, expected {}", extra.size(),
                            fine.op.extra_diagonal.size()));
  std::copy(extra.begin(), extra.end(), fine.op.extra_diagonal.begin());
  compute_diagonals();
}

void MultigridCG::compute_diagonals() {
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    Level& level = levels_[l];
    CellOperator& op = level.op;
    if (l > 0) {  // restrict the extra diagonal by summation over the children
      const Level& fine = levels_[l - 1];
      restrict_sum(fine.op.cells, op.cells, fine.shift(), fine.op.extra_diagonal.data(), op.extra_diagonal.data());
    }
    // diag = e_c + Σ K_f over the faces with a neighbour across, added axis by axis, low face first.
    level.diag.resize(volume(op.cells));
    const Index3& n = op.cells;
    parallel_rows(n, volume(n), [&](int j, int k) {
      const std::size_t row = linear(n, 0, j, k);
      const RowCouplings c = row_couplings(op, j, k);
      for (int i = 0; i < n[0]; ++i) {
        double d = op.extra_diagonal[row + static_cast<std::size_t>(i)];
        if (i > 0 || op.periodic[0]) d += c.kx[i];
        if (i < n[0] - 1 || op.periodic[0]) d += c.kx[op.periodic[0] && i == n[0] - 1 ? 0 : i + 1];
        if (c.jm >= 0) d += c.ky_lo[i];
        if (c.jp >= 0) d += c.ky_hi[i];
        if (c.km >= 0) d += c.kz_lo[i];
        if (c.kp >= 0) d += c.kz_hi[i];
        level.diag[row + static_cast<std::size_t>(i)] = d;
      }
    });
  }
}

template <class FinishRow>
void MultigridCG::apply_rows(const Level& level, const double* x, double* y, FinishRow&& finish_row) {
  // Row by row: the y and z neighbours of a row exist or not as a whole, and along x only the two
  // end nodes need care, so the inner loop is branch-free and vectorises. finish_row(first, count)
  // then works on the row of y while it is in cache (a Jacobi update, or nothing).
  const CellOperator& op = level.op;
  const int nx = op.cells[0];
  parallel_rows(op.cells, volume(op.cells), [&](int j, int k) {
    const RowCouplings c = row_couplings(op, j, k);
    const double *kx = c.kx, *ky_lo = c.ky_lo, *ky_hi = c.ky_hi, *kz_lo = c.kz_lo, *kz_hi = c.kz_hi;
    const double* xc = x + linear(op.cells, 0, j, k);
    double* yc = y + linear(op.cells, 0, j, k);
    const double* diag = level.diag.data() + linear(op.cells, 0, j, k);
    const double* xjm = c.jm >= 0 ? x + linear(op.cells, 0, c.jm, k) : nullptr;
    const double* xjp = c.jp >= 0 ? x + linear(op.cells, 0, c.jp, k) : nullptr;
    const double* xkm = c.km >= 0 ? x + linear(op.cells, 0, j, c.km) : nullptr;
    const double* xkp = c.kp >= 0 ? x + linear(op.cells, 0, j, c.kp) : nullptr;
    if (xjm && xjp && xkm && xkp && nx > 2) {
      // Every y and z neighbour row exists (the usual case; always on axes periodic in y and z):
      // one pass over the row, in the same order of operations as the general path below.
      interior_row(nx, diag, xc, kx, ky_lo, ky_hi, kz_lo, kz_hi, xjm, xjp, xkm, xkp, yc);
      for (int i : {0, nx - 1}) {
        double v = diag[i] * xc[i];
        if (i == 0) {
          v -= kx[1] * xc[1];
          if (op.periodic[0]) v -= kx[0] * xc[nx - 1];
        } else {
          v -= kx[nx - 1] * xc[nx - 2];
          if (op.periodic[0]) v -= kx[0] * xc[0];
        }
        v -= ky_lo[i] * xjm[i];
        v -= ky_hi[i] * xjp[i];
        v -= kz_lo[i] * xkm[i];
        v -= kz_hi[i] * xkp[i];
        yc[i] = diag[i] == 0.0 ? xc[i] : v;
      }
      finish_row(linear(op.cells, 0, j, k), nx);
      return;
    }
    for (int i = 0; i < nx; ++i) yc[i] = diag[i] * xc[i];
    // x neighbours: interior nodes, then the two ends (wrapped on a periodic axis).
    for (int i = 1; i < nx - 1; ++i) yc[i] -= kx[i] * xc[i - 1] + kx[i + 1] * xc[i + 1];
    if (nx > 1) {
      yc[0] -= kx[1] * xc[1];
      yc[nx - 1] -= kx[nx - 1] * xc[nx - 2];
      if (op.periodic[0]) {
        yc[0] -= kx[0] * xc[nx - 1];
        yc[nx - 1] -= kx[0] * xc[0];
      }
    }
    if (xjm) for (int i = 0; i < nx; ++i) yc[i] -= ky_lo[i] * xjm[i];
    if (xjp) for (int i = 0; i < nx; ++i) yc[i] -= ky_hi[i] * xjp[i];
    if (xkm) for (int i = 0; i < nx; ++i) yc[i] -= kz_lo[i] * xkm[i];
    if (xkp) for (int i = 0; i < nx; ++i) yc[i] -= kz_hi[i] * xkp[i];
    for (int i = 0; i < nx; ++i)
      if (diag[i] == 0.0) yc[i] = xc[i];  // inactive node: identity row
    finish_row(linear(op.cells, 0, j, k), nx);
  });
}

void MultigridCG::apply(const Level& level, const double* x, double* y) {
  apply_rows(level, x, y, [](std::size_t, int) {});
}

void MultigridCG::apply(std::span<const double> x, std::span<double> y) const {
  apply(levels_[0], x.data(), y.data());
}

void MultigridCG::smooth(Level& level, double* x, const double* b, int sweeps, bool from_zero) {
  // Damped Jacobi, x ← x + ω D⁻¹ (b − A x): symmetric, so the V-cycle is a symmetric preconditioner
  // for CG. Each sweep reads one buffer and writes the other (x and the level's r); a sweep from
  // x = 0 is ω D⁻¹ b and applies no operator. The first buffer is chosen so that the last sweep
  // lands in x.
  const std::size_t n = volume(level.op.cells);
  double* r = level.r.data();
  const int applied = from_zero ? sweeps - 1 : sweeps;
  double* current = x;
  if (from_zero) {
    current = applied % 2 == 0 ? x : r;
    parallel_for(n, kParallelCells, [&](std::size_t u) {
      const double d = level.diag[u] > 0.0 ? level.diag[u] : 1.0;
      current[u] = kJacobiDamping * b[u] / d;
    });
  }
  for (int s = 0; s < applied; ++s) {
    double* next = current == x ? r : x;
    apply_rows(level, current, next, [&](std::size_t first, int count) {
      for (std::size_t u = first; u < first + static_cast<std::size_t>(count); ++u) {
        const double d = level.diag[u] > 0.0 ? level.diag[u] : 1.0;
        next[u] = current[u] + kJacobiDamping * (b[u] - next[u]) / d;
      }
    });
    current = next;
  }
  if (current != x) std::copy(current, current + n, x);
}

void MultigridCG::coarse_solve(Level& level, double* x, const double* b) {
  // Jacobi-preconditioned CG to a tight tolerance: close enough to an exact coarse solve that the
  // V-cycle stays a fixed linear (symmetric) preconditioner.
  const std::size_t n = volume(level.op.cells);
  std::vector<double>& r = level.r;
  std::vector<double>& z = level.cg_z;
  std::vector<double>& p = level.cg_p;
  std::vector<double>& q = level.cg_q;
  z.resize(n);
  p.resize(n);
  q.resize(n);
  std::fill(x, x + n, 0.0);
  double bb = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    r[c] = b[c];
    bb += b[c] * b[c];
  }
  if (bb == 0.0) return;
  auto precondition = [&](const std::vector<double>& in, std::vector<double>& out) {
    for (std::size_t c = 0; c < n; ++c) out[c] = in[c] / (level.diag[c] > 0 ? level.diag[c] : 1.0);
    if (singular_) {
      double mean = 0.0, count = 0.0;
      for (std::size_t c = 0; c < n; ++c)
        if (level.diag[c] > 0) mean += out[c], count += 1;
      mean /= count;
      for (std::size_t c = 0; c < n; ++c)
        if (level.diag[c] > 0) out[c] -= mean;
    }
  };
  precondition(r, z);
  p = z;
  double rz = std::inner_product(r.begin(), r.end(), z.begin(), 0.0);
  for (int it = 0; it < 20 * static_cast<int>(std::cbrt(static_cast<double>(n))) + 200; ++it) {
    apply(level, p.data(), q.data());
    const double pq = std::inner_product(p.begin(), p.end(), q.begin(), 0.0);
    if (!(pq > 0.0)) break;  // converged to round-off (or b outside the range of A)
    const double alpha = rz / pq;
    double rr = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
      x[c] += alpha * p[c];
      r[c] -= alpha * q[c];
      rr += r[c] * r[c];
    }
    if (rr <= 1e-20 * bb) break;
    precondition(r, z);
    const double rz_new = std::inner_product(r.begin(), r.end(), z.begin(), 0.0);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t c = 0; c < n; ++c) p[c] = z[c] + beta * p[c];
  }
}

void MultigridCG::restrict_residual(std::size_t l, const double* fine, double* coarse,
                                    bool x_done) {
  Level& level = levels_[l];
  if (settings_.coarse_space == CoarseSpace::aggregation) {
    restrict_sum(level.op.cells, levels_[l + 1].op.cells, level.shift(), fine, coarse);
    return;
  }
  // Pᵀ = P_2ᵀ P_1ᵀ P_0ᵀ: the halved axes in order, through the intermediate grids; with x_done the
  // pass along x has been made row by row with the residual (v_cycle) into restricted_x(l).
  Transfer& t = level.transfer;
  const double* in = x_done ? restricted_x(l, coarse) : fine;
  int stage = x_done ? 1 : 0;
  for (int a = x_done ? 1 : 0; a <= t.last_axis; ++a) {
    if (!level.coarsened[a]) continue;
    const auto sa = static_cast<std::size_t>(a);
    double* out = a == t.last_axis ? coarse : t.stage[stage].data();
    restrict_along(a, t.dims[sa], t.dims[sa + 1], t.parent[sa], t.neighbor[sa], t.sources[sa],
                   t.parent_weight[sa].data(), t.neighbor_weight[sa].data(), in, out,
                   volume(t.dims[0]));
    in = out;
    stage ^= 1;
  }
}

double* MultigridCG::restricted_x(std::size_t l, double* coarse) {
  Transfer& t = levels_[l].transfer;
  return t.last_axis == 0 ? coarse : t.stage[0].data();
}

const double* MultigridCG::interpolate_correction(std::size_t l, const double* coarse, double* fine,
                                                  bool stop_before_x) {
  // P = P_0 P_1 P_2: the halved axes in reverse order; with stop_before_x the pass along x is left
  // to the caller, which gets its input.
  Level& level = levels_[l];
  Transfer& t = level.transfer;
  const double* in = coarse;
  int stage = 0;
  for (int a = 2; a >= t.first_axis; --a) {
    if (!level.coarsened[a]) continue;
    if (a == 0 && stop_before_x) return in;
    const auto sa = static_cast<std::size_t>(a);
    double* out = a == t.first_axis ? fine : t.stage[stage].data();
    interpolate_along(a, t.dims[sa], t.dims[sa + 1], t.parent[sa], t.neighbor[sa],
                      t.parent_weight[sa].data(), t.neighbor_weight[sa].data(), in, out,
                      volume(t.dims[0]));
    in = out;
    stage ^= 1;
  }
  return in;
}

void MultigridCG::v_cycle(std::size_t l, double* x, const double* b) {
  Level& level = levels_[l];
  if (l + 1 == levels_.size()) {
    coarse_solve(level, x, b);
    return;
  }
  smooth(level, x, b, settings_.smoothing_sweeps, /*from_zero=*/true);
  Level& coarse = levels_[l + 1];
  const Index3& nf = level.op.cells;
  const Index3& nc = coarse.op.cells;
  const auto nf0 = static_cast<std::size_t>(nf[0]), nc0 = static_cast<std::size_t>(nc[0]);
  const bool interpolating = settings_.coarse_space == CoarseSpace::interpolating;
  // With the interpolating space and x halved, the transfers' passes along x are made row by row
  // with the residual and the correction, while the row is in cache.
  const bool fuse_x = interpolating && level.coarsened[0];
  const Transfer& t = level.transfer;
  // Residual, restricted to the coarse level (Pᵀ).
  double* r = level.r.data();
  double* rx = fuse_x ? restricted_x(l, coarse.b.data()) : nullptr;
  apply_rows(level, x, r, [&](std::size_t first, int count) {
    for (std::size_t c = first; c < first + static_cast<std::size_t>(count); ++c) r[c] = b[c] - r[c];
    if (fuse_x)
      restrict_row_x(nf0, nc0, t.parent[0].data(), t.neighbor[0].data(), t.sources[0].data(),
                     t.parent_weight[0].data() + first, t.neighbor_weight[0].data() + first,
                     r + first, rx + first / nf0 * nc0);
  });
  restrict_residual(l, r, coarse.b.data(), fuse_x);
  v_cycle(l + 1, coarse.x.data(), coarse.b.data());
  // x += (coarse correction) · P x_c on the active nodes, fine rows in parallel.
  const double correction = settings_.coarse_correction;
  if (interpolating) {
    const double* cx = interpolate_correction(l, coarse.x.data(), r, fuse_x);
    parallel_rows(nf, volume(nf), [&](int j, int k) {
      const std::size_t row = linear(nf, 0, j, k);
      if (fuse_x)
        interpolate_row_x(nf0, t.parent[0].data(), t.neighbor[0].data(),
                          t.parent_weight[0].data() + row, t.neighbor_weight[0].data() + row,
                          cx + row / nf0 * nc0, r + row);
      for (std::size_t c = row; c < row + nf0; ++c)
        if (level.diag[c] > 0.0) x[c] += correction * r[c];
    });
  } else {
    const std::array<int, 3> shift = level.shift();
    parallel_rows(nf, volume(nf), [&](int j, int k) {
      const std::size_t row = linear(nf, 0, j, k);
      const double* coarse_row = coarse.x.data() + linear(nc, 0, j >> shift[1], k >> shift[2]);
      for (int i = 0; i < nf[0]; ++i)
        if (level.diag[row + i] > 0.0) x[row + i] += correction * coarse_row[i >> shift[0]];
    });
  }
  // Post-smoothing with the same symmetric smoother keeps the cycle symmetric.
  smooth(level, x, b, settings_.smoothing_sweeps, /*from_zero=*/false);
}

void MultigridCG::remove_mean(std::span<double> v, const Level& level) const {
  double mean = 0.0, count = 0.0;
  for (std::size_t c = 0; c < v.size(); ++c)
    if (level.diag[c] > 0) mean += v[c], count += 1;
  if (count == 0) return;
  mean /= count;
  for (std::size_t c = 0; c < v.size(); ++c)
    if (level.diag[c] > 0) v[c] -= mean;
}

SolveReport MultigridCG::solve(std::span<const double> b_in, std::span<double> x) {
  const Level& fine = levels_[0];
  const std::size_t n = volume(fine.op.cells);
  if (b_in.size() != n || x.size() != n)
    throw Error(fmt::format("MultigridCG::solve: vectors of {} and {} entries, expected {}", b_in.size(),
                            x.size(), n));
  // b restricted to active cells (and to zero mean for a singular operator).
  std::vector<double>& b = fine_work_;
  parallel_for(n, kParallelCells, [&](std::size_t c) {
    b[c] = fine.diag[c] > 0 ? b_in[c] : 0.0;
    if (fine.diag[c] == 0) x[c] = 0.0;
  });
  if (singular_) remove_mean(b, fine);
  const double bb = dot(b, b);
  SolveReport report;
  if (bb == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    return report;
  }
  apply(fine, x.data(), q_.data());
  parallel_for(n, kParallelCells, [&](std::size_t c) { r_[c] = b[c] - q_[c]; });
  double rr = dot(r_, r_);
  report.relative_residual = std::sqrt(rr / bb);
  if (report.relative_residual <= settings_.tolerance) return report;
  v_cycle(0, z_.data(), r_.data());
  if (singular_) remove_mean(z_, fine);
  p_ = z_;
  double rz = dot(r_, z_);
  for (int it = 1; it <= settings_.max_iterations; ++it) {
    apply(fine, p_.data(), q_.data());
    const double pq = dot(p_, q_);
    if (!(pq > 0.0)) break;  // the residual is at round-off
    const double alpha = rz / pq;
    parallel_for(n, kParallelCells, [&](std::size_t c) {
      x[c] += alpha * p_[c];
      r_[c] -= alpha * q_[c];
    });
    // A singular operator's residual must stay in its range (zero mean); round-off drifts it out,
    // and CG then stalls near 1e-9 (measured on the periodic cylinder arrays).
    if (singular_) remove_mean(r_, fine);
    rr = dot(r_, r_);
    report.iterations = it;
    report.relative_residual = std::sqrt(rr / bb);
    if (report.relative_residual <= settings_.tolerance) break;
    v_cycle(0, z_.data(), r_.data());
    if (singular_) remove_mean(z_, fine);
    const double rz_new = dot(r_, z_);
    const double beta = rz_new / rz;
    rz = rz_new;
    parallel_for(n, kParallelCells, [&](std::size_t c) { p_[c] = z_[c] + beta * p_[c]; });
  }
  report.converged = report.relative_residual <= settings_.tolerance;
  if (singular_) remove_mean(x, fine);
  return report;
}

}  // namespace clog::fluid
