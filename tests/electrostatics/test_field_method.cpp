// Method selection (make_field_solver, CoulombEffect): names and boundary conditions, "auto", the
// refusals; and that the methods agree where their boundary conditions meet.
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/electrostatics.hpp>

#include "error_norms.hpp"

using namespace clog;
using namespace clog::electrostatics;

TEST_CASE("make_field_solver: auto follows the periodicity and the number of charges") {
  const Vec3 hi(3e-4, 3e-5, 4e-5);
  CHECK(make_field_solver({.expected_charges = 100})->name() == "direct sum");
  CHECK(make_field_solver({.expected_charges = 10 * fmm_crossover_charges(1e-6)})->name() == "fmm");
  // The crossover comes from the FMM's cost model: it rises with the FMM's order as requests get
  // finer (the direct sum's cost does not change), and lies where the measured one does
  // (benchmarks/README.md, "The FMM's cost model": between 2000 and 16 000 charges for 1e-3 … 1e-8).
  std::size_t previous = 0;
  for (const double accuracy : {1e-3, 1e-4, 1e-6, 1e-8, 1e-10}) {
    const std::size_t crossover = fmm_crossover_charges(accuracy);
    INFO("accuracy " << accuracy << ": crossover " << crossover);
    CHECK(crossover >= previous);
    CHECK(crossover >= 2000);
    CHECK(crossover <= 16000);
    previous = crossover;
    CHECK(make_field_solver({.accuracy = accuracy, .expected_charges = crossover / 2})->name() == "direct sum");
    CHECK(make_field_solver({.accuracy = accuracy, .expected_charges = 2 * crossover})->name() == "fmm");
  }
  CHECK(make_field_solver({.periodicity = Periodicity::yz, .box_hi = hi, .expected_charges = 100})->name() ==
        "slab ewald (periodic yz)");
  CHECK(make_field_solver({.periodicity = Periodicity::yz, .box_hi = hi, .expected_charges = 100000})->name() ==
        "slab pme (periodic yz)");
  CHECK(make_field_solver({.periodicity = Periodicity::xyz, .box_hi = hi, .expected_charges = 100000})->name() == "pme");
  CHECK(make_field_solver({.method = "fmm"})->name() == "fmm");
  CHECK(CoulombEffect(FieldMethodParams{.periodicity = Periodicity::yz, .box_hi = hi}).name() ==
        "coulomb (slab ewald (periodic yz))");
}

TEST_CASE("make_field_solver refuses a method that does not suit the boundary conditions") {
  CHECK_THROWS_WITH(make_field_solver({.method = "direct", .periodicity = Periodicity::yz, .box_hi = Vec3(1, 1, 1)}),
                    Catch::Contains("open boundaries"));
  CHECK_THROWS_WITH(make_field_solver({.method = "pme"}), Catch::Contains("periodicity"));
  CHECK_THROWS_WITH(make_field_solver({.method = "multigrid"}), Catch::Contains("multigrid"));
}

TEST_CASE("one accuracy rule for every method: 1e-12 to 0.1") {
  // Issue 15, item 16: direct and auto took 2, NaN and −1, Ewald and PME took 1e-20 (an 80³ grid)
  // while the FMM refused below 1e-12.
  const Vec3 hi(1e-4, 1e-4, 1e-4);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const char* method : {"direct", "auto", "fmm", "ewald", "pme"}) {
    INFO(method);
    const bool periodic = std::string(method) == "ewald" || std::string(method) == "pme";
    FieldMethodParams p{.method = method, .periodicity = periodic ? Periodicity::xyz : Periodicity::none, .box_hi = hi};
    for (double bad : {2.0, nan, -1.0, 1e-20, 0.0}) {
      p.accuracy = bad;
      CHECK_THROWS_WITH(make_field_solver(p), Catch::Contains("accuracy") && Catch::Contains("1e-12 <= accuracy <= 0.1"));
    }
    for (double good : {min_accuracy, 1e-6, max_accuracy}) {
      p.accuracy = good;
      CHECK_NOTHROW(make_field_solver(p));
    }
  }
}

TEST_CASE("net charge: the open methods agree with each other, the slab with its own images") {
  // Open boundaries: FMM and direct sum see the same physical (non-neutral) system; the slab's
  // treatment is checked against image sums in test_slab.cpp; the triply periodic ones carry the
  // neutralising background (test_ewald.cpp). Here: one-sign charges, FMM against direct.
  Rng rng(4);
  std::vector<Vec3> x;
  std::vector<double> q;
  for (int i = 0; i < 3000; ++i) {
    x.emplace_back(rng.uniform(0, 3e-4), rng.uniform(0, 3e-5), rng.uniform(0, 4e-5));
    q.push_back(rng.uniform(0.5e-15, 1.5e-15));
  }
  std::vector<Vec3> E_direct(x.size()), E_fmm(x.size());
  make_field_solver({.method = "direct"})->compute({x, q, {}}, E_direct, {});
  make_field_solver({.method = "fmm", .accuracy = 1e-6})->compute({x, q, {}}, E_fmm, {});
  CHECK(testing::relative_l2_error(E_fmm, E_direct) <= 1e-6);  // the FMM's requested accuracy
}
