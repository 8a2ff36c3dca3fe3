// The multigrid-preconditioned CG against an independent sparse direct solve (Eigen's LDLᵀ) of the
// same 7-point operator with random face couplings, for every combination of boundary types.
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "clog/fluid/multigrid_cg.hpp"

using namespace clog;
using namespace clog::fluid;

namespace {

std::size_t volume(const Index3& n) { return static_cast<std::size_t>(n[0] * n[1] * n[2]); }

/// Assembles the operator of CellOperator explicitly from MultigridCG::apply on unit vectors.
Eigen::SparseMatrix<double> assemble(const MultigridCG& solver, std::size_t n) {
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> e(n, 0.0), y(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    e[c] = 1.0;
    solver.apply(e, y);
    for (std::size_t r = 0; r < n; ++r)
      if (y[r] != 0.0) t.emplace_back(static_cast<int>(r), static_cast<int>(c), y[r]);
    e[c] = 0.0;
  }
  Eigen::SparseMatrix<double> a(static_cast<int>(n), static_cast<int>(n));
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

}  // namespace

TEST_CASE("MGPCG solves the cell operator to its tolerance", "[fluid][pressure]") {
  // Both coarse spaces, on even and odd node counts (an odd count leaves a single child at the
  // end), bounded and periodic axes, with and without a null space.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coupling(0.5, 2.0);
  using Space = MultigridCG::CoarseSpace;
  for (Space space : {Space::aggregation, Space::interpolating})
    for (int variant = 0; variant < 4; ++variant) {
      const Index3 cells = variant == 3 ? Index3{15, 11, 9} : Index3{16, 12, 8};
      CellOperator op;
      op.cells = cells;
      op.periodic = {variant == 2, true, variant != 0};
      for (int a = 0; a < 3; ++a) {
        Index3 fe = cells;
        if (!op.periodic[a]) fe[a] += 1;
        op.face_coupling[a].resize(volume(fe));
        for (double& k : op.face_coupling[a]) k = coupling(rng);
      }
      // A Dirichlet-like extra diagonal on the high-x layer (none in variant 2: singular).
      op.extra_diagonal.assign(volume(cells), 0.0);
      if (variant != 2)
        for (int k = 0; k < cells[2]; ++k)
          for (int j = 0; j < cells[1]; ++j)
            op.extra_diagonal[static_cast<std::size_t>(cells[0] - 1 +
                                                       cells[0] * (j + cells[1] * k))] = 3.0;
      // Close a block of faces: an embedded solid with inactive cells inside.
      for (int a = 0; a < 3; ++a) {
        Index3 fe = cells;
        if (!op.periodic[a]) fe[a] += 1;
        for (int k = 2; k < 5; ++k)
          for (int j = 3; j < 7; ++j)
            for (int i = 5; i < 9; ++i)
              op.face_coupling[a][static_cast<std::size_t>(i + fe[0] * (j + fe[1] * k))] = 0.0;
      }
      MultigridCG solver(op, {.tolerance = 1e-12, .coarsest_cells = 64, .coarse_space = space});
      const std::size_t n = volume(cells);
      std::vector<double> b(n), x(n, 0.0);
      std::uniform_real_distribution<double> u(-1, 1);
      for (double& v : b) v = u(rng);
      for (std::size_t c = 0; c < n; ++c)
        if (!solver.active(c)) b[c] = 0.0;
      if (solver.singular()) {
        double mean = 0, cnt = 0;
        for (std::size_t c = 0; c < n; ++c)
          if (solver.active(c)) mean += b[c], cnt += 1;
        for (std::size_t c = 0; c < n; ++c)
          if (solver.active(c)) b[c] -= mean / cnt;
      }
      const SolveReport r = solver.solve(b, x);
      INFO("space " << static_cast<int>(space) << " variant " << variant << " iterations "
                    << r.iterations << " levels " << solver.level_count());
      CHECK(r.converged);
      CHECK(r.iterations <
            60);  // multigrid preconditioning: far fewer than the ~n^{1/3}·10 of plain CG
      CHECK(solver.level_count() >= 2);
      // Independent reference: sparse LDLᵀ of the assembled operator (pinned at one cell if
      // singular).
      Eigen::SparseMatrix<double> a = assemble(solver, n);
      Eigen::VectorXd rhs = Eigen::Map<Eigen::VectorXd>(b.data(), static_cast<int>(n));
      if (solver.singular()) {
        a.coeffRef(0, 0) += 1.0;  // pins the constant; compare after removing the mean
      }
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
      REQUIRE(ldlt.info() == Eigen::Success);
      Eigen::VectorXd ref = ldlt.solve(rhs);
      Eigen::VectorXd got = Eigen::Map<Eigen::VectorXd>(x.data(), static_cast<int>(n));
      if (solver.singular()) {
        double mr = 0, mg = 0, cnt = 0;
        for (std::size_t c = 0; c < n; ++c)
          if (solver.active(c))
            mr += ref[static_cast<int>(c)], mg += got[static_cast<int>(c)], cnt += 1;
        for (std::size_t c = 0; c < n; ++c)
          if (solver.active(c))
            ref[static_cast<int>(c)] -= mr / cnt, got[static_cast<int>(c)] -= mg / cnt;
      }
      // A relative residual of 1e-12 bounds the error by κ·1e-12; κ ≲ 1e4 here, so 1e-7 is safe.
      CHECK((got - ref).norm() <= 1e-7 * ref.norm());
    }
}

TEST_CASE("The interpolating coarse space converges in fewer MGPCG iterations than aggregation",
          "[fluid][pressure]") {
  // −∇·(β∇ψ) = r on the paper's pore at its default grid (150 × 15 × 20 cells, periodic in y and
  // z, Dirichlet at the outlet) with a smoothly varying β (a deposit's gas fraction, 0.5 … 1), the
  // fiber's cells inactive; to 1e-8. Aggregation with the gas solver's over-correction 1.8 against
  // the interpolating space at 1. Both are checked against the residual they report.
  const Index3 cells{150, 15, 20};
  CellOperator op;
  op.cells = cells;
  op.periodic = {false, true, true};
  // Positions in cells from the low corner; the fiber (r_f = 5 cells) at x = 50 on the y = 0 seam.
  auto fiber_distance2 = [&](double x, double y) {
    const double dy = std::min(y, cells[1] - y);
    return (x - 50.0) * (x - 50.0) + dy * dy;
  };
  auto beta = [&](double x, double y) {
    return 1.0 - 0.5 * std::exp(-fiber_distance2(x, y) / 64.0);
  };
  auto solid = [&](int i, int j) { return fiber_distance2(i + 0.5, j + 0.5) < 25.0; };
  for (int a = 0; a < 3; ++a) {
    Index3 fe = cells;
    if (!op.periodic[a]) fe[a] += 1;
    op.face_coupling[a].assign(volume(fe), 0.0);
    for (int k = 0; k < fe[2]; ++k)
      for (int j = 0; j < fe[1]; ++j)
        for (int i = 0; i < fe[0]; ++i) {
          // Face (i, j, k) normal to a is the low face of cell (i, j, k): between it and lo.
          Index3 hi{i, j, k}, lo{i, j, k};
          lo[a] -= 1;
          if (!op.periodic[a] && (lo[a] < 0 || hi[a] >= cells[a]))
            continue;  // the ends couple nothing
          lo[a] = (lo[a] + cells[a]) % cells[a];
          if (solid(hi[0], hi[1]) || solid(lo[0], lo[1])) continue;
          op.face_coupling[a][static_cast<std::size_t>(i + fe[0] * (j + fe[1] * k))] =
              beta(a == 0 ? i : i + 0.5, a == 1 ? j : j + 0.5);
        }
  }
  op.extra_diagonal.assign(volume(cells), 0.0);
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      op.extra_diagonal[static_cast<std::size_t>(cells[0] - 1 + cells[0] * (j + cells[1] * k))] =
          2.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const std::size_t n = volume(cells);
  std::vector<double> b(n);
  for (double& v : b) v = value(rng);
  using Space = MultigridCG::CoarseSpace;
  int iterations[2] = {0, 0};
  for (Space space : {Space::aggregation, Space::interpolating}) {
    const double correction = space == Space::aggregation ? 1.8 : 1.0;
    MultigridCG solver(op,
                       {.tolerance = 1e-8, .coarse_correction = correction, .coarse_space = space});
    std::vector<double> x(n, 0.0), ax(n);
    const SolveReport r = solver.solve(b, x);
    REQUIRE(r.converged);
    solver.apply(x, ax);
    double res = 0.0, norm = 0.0;
    for (std::size_t c = 0; c < n; ++c)
      if (solver.active(c)) res += (b[c] - ax[c]) * (b[c] - ax[c]), norm += b[c] * b[c];
    CHECK(std::sqrt(res / norm) <= 1.01e-8);  // the reported residual is the true one (round-off)
    iterations[space == Space::interpolating ? 1 : 0] = r.iterations;
  }
  INFO("aggregation " << iterations[0] << ", interpolating " << iterations[1] << " iterations");
  CHECK(iterations[1] < iterations[0]);
}

TEST_CASE("MGPCG's operator is the 7-point operator of its definition", "[fluid][pressure]") {
  // (A x)_c = e_c x_c + Σ_faces K_f (x_c − x_nb), built here face by face from CellOperator's own
  // definition, against MultigridCG::apply on a random vector: row by row, for bounded and periodic
  // axes in every direction (the apply's fast path needs both y and z neighbour rows, its general
  // path the rest), with an inactive block (identity rows). Tolerance: round-off of 7 terms.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coupling(0.5, 2.0), value(-1.0, 1.0);
  for (int variant = 0; variant < 4; ++variant) {
    const Index3 cells{7, 5, 4};
    CellOperator op;
    op.cells = cells;
    op.periodic = {variant == 2, variant != 3, variant >= 1};
    std::array<Index3, 3> fe;
    for (int a = 0; a < 3; ++a) {
      fe[a] = cells;
      if (!op.periodic[a]) fe[a][a] += 1;
      op.face_coupling[a].resize(volume(fe[a]));
      for (double& k : op.face_coupling[a]) k = coupling(rng);
    }
    op.extra_diagonal.resize(volume(cells));
    for (double& e : op.extra_diagonal) e = 0.5 * coupling(rng);
    const Index3 solid{3, 2, 1};  // one inactive node: every face around it closed, no extra diagonal
    auto cell = [&](int i, int j, int k) { return static_cast<std::size_t>(i + cells[0] * (j + cells[1] * k)); };
    auto face = [&](int a, Index3 f) { return static_cast<std::size_t>(f[0] + fe[a][0] * (f[1] + fe[a][1] * f[2])); };
    op.extra_diagonal[cell(solid[0], solid[1], solid[2])] = 0.0;
    for (int a = 0; a < 3; ++a) {
      Index3 hi = solid;
      hi[a] += 1;
      op.face_coupling[a][face(a, solid)] = 0.0;
      op.face_coupling[a][face(a, hi)] = 0.0;
    }
    MultigridCG solver(op, {});
    const std::size_t n = volume(cells);
    std::vector<double> x(n), y(n);
    for (double& v : x) v = value(rng);
    solver.apply(x, y);
    for (int k = 0; k < cells[2]; ++k)
      for (int j = 0; j < cells[1]; ++j)
        for (int i = 0; i < cells[0]; ++i) {
          const Index3 c{i, j, k};
          const std::size_t ci = cell(i, j, k);
          double expected = op.extra_diagonal[ci] * x[ci];
          bool coupled = op.extra_diagonal[ci] > 0.0;
          for (int a = 0; a < 3; ++a)
            for (int side = 0; side < 2; ++side) {
              Index3 nb = c, f = c;
              nb[a] += side == 0 ? -1 : 1;
              if (side == 1) f[a] += 1;
              if (nb[a] < 0 || nb[a] >= cells[a]) {
                if (!op.periodic[a]) continue;  // the end of a bounded axis couples nothing
                nb[a] = (nb[a] + cells[a]) % cells[a];
                f[a] %= cells[a];
              }
              const double kf = op.face_coupling[a][face(a, f)];
              expected += kf * (x[ci] - x[cell(nb[0], nb[1], nb[2])]);
              coupled = coupled || kf > 0.0;
            }
          if (!coupled) expected = x[ci];  // inactive: identity row
          INFO("variant " << variant << " node " << i << "," << j << "," << k);
          CHECK(y[ci] == Approx(expected).epsilon(1e-13).margin(1e-13));
        }
  }
  CHECK_THROWS_WITH(MultigridCG(CellOperator{}, {.smoothing_sweeps = 0}),
                    Catch::Contains("smoothing_sweeps") && Catch::Contains(">= 1"));
}
