#pragma once
/// @file
/// Choosing a field method by name or by the boundary conditions and the number of charges:
/// the one place where "direct", "fmm", "ewald", "pme" and "auto" are turned into a FieldSolver
/// (used by CoulombEffect and the clog_field example).

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "clog/core/units.hpp"
#include "clog/electrostatics/field_solver.hpp"
#include "clog/electrostatics/image_treatment.hpp"

namespace clog::electrostatics {

/// Boundary conditions of the field.
enum class Periodicity {
  none,  ///< open in all directions (DirectSum, FastMultipole)
  yz,    ///< periodic in y and z, open in x: the paper's scene (SlabEwald)
  xyz,   ///< triply periodic with the neutralising background (Ewald, ParticleMeshEwald)
};

/// What make_field_solver needs.
struct FieldMethodParams {
  std::string method = "auto";  ///< direct | fmm | ewald | pme | auto
  Periodicity periodicity = Periodicity::none;
  /// Which periodic images act (with periodicity none all three coincide): all — the lattice sum
  /// (SlabEwald, Ewald, PME; method ewald, pme or auto); open or shell — ImageSum (method direct
  /// or auto), exact for its definition.
  ImageTreatment images = ImageTreatment::all;
  Vec3 box_lo = Vec3::Zero();   ///< domain corners, m (periodic: the period box; yz: x range of the charges)
  Vec3 box_hi = Vec3::Zero();
  double accuracy = 1e-6;       ///< relative field error of the approximate methods
  double permittivity = units::vacuum_permittivity;  ///< ε, F/m
  std::size_t expected_charges = 0;  ///< for "auto": the number of charges it will see
  double reuse_distance = 0.0;  ///< FMM tree reuse, m (FmmParams::reuse_distance)
  /// Wrap the method in StaticCakeField, so that the field of the static charges is cached and
  /// updated charge by charge; CoulombEffect marks the particles flagged deposited as static at
  /// every evaluation. Open boundaries, or a periodicity with images open or shell (the finite
  /// image sums); not the lattice sums (images all).
  bool cache_deposited = false;
  /// With cache_deposited: how far a static charge may move before its cached contribution is
  /// updated, m (StaticCakeField's tolerance; 0: at any motion, exact).
  double cache_tolerance = 0.0;
};

/// Above this many charges "auto" picks the FMM over the direct sum in open space, for a
/// requested accuracy: where the FMM's cost model (FastMultipole::modeled_seconds, a later call
/// on uniform random charges, θ and leaf size chosen as compute() does) falls below the direct
/// sum's N (N − 1) pairs (FastMultipole::modeled_direct_seconds). Found by bisection once per
/// accuracy (tens of ms) and cached; about 4000 at 1e-3 … 1e-6 (benchmarks/README.md, "The FMM's
/// cost model", which measures both sides around it).
std::size_t fmm_crossover_charges(double accuracy);

/// The solver for `params`. A periodicity with images open or shell: ImageSum (method direct or
/// auto; the box's periodic axes as its period box). Otherwise, "auto": open — DirectSum below fmm_crossover_charges(accuracy), else
/// FastMultipole; yz — SlabEwald (classic Ewald below 1000 charges, PME above); xyz — Ewald below
/// 1000 charges, ParticleMeshEwald above. An explicit method must suit the periodicity: direct and
/// fmm are open-boundary; ewald and pme are xyz, or yz through SlabEwald. With cache_deposited the
/// method (open-boundary, or the image sum) computes the static charges' own field inside a
/// StaticCakeField. Throws Error otherwise.
std::unique_ptr<FieldSolver> make_field_solver(const FieldMethodParams& params);

}  // namespace clog::electrostatics
