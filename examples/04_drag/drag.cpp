// =================================================================================================
// Example 04 — drag closures: the friction factor f(Re_p, φ_f) of the paper's Eq. (5)
// =================================================================================================
//
// What this example shows
// -----------------------
// The drag on a particle in a suspension is Stokes' drag times a friction factor,
//     F = −3π μ_f d_p (v − v_f) f(Re_p, φ_f),      Re_p = ρ_f φ_f |v_f − v| d_p / μ_f,
// where φ_f is the local gas fraction and Re_p is built on the diameter and the superficial slip.
// clog::drag ships four closures behind one interface (clog::drag::DragClosure):
//     stokes     f = 1
//     benyahia   Benyahia–Syamlal–O'Brien (2006) extension of Hill–Koch–Ladd (the paper's choice)
//     wen-yu     Wen & Yu (1966)
//     di-felice  Di Felice (1994)
// This driver picks one by its keyword from the library's one table (make_drag_closure) and
// prints f for one (φ, Re_p), or a CSV grid to compare the closures.
//
// Builds on: nothing. Expected output: README.md beside this file.
//
// Run: build/bin/clog_drag --closure stokes|benyahia|wen-yu|di-felice --solid-fraction PHI
//                          --reynolds RE
//      build/bin/clog_drag --table [--closure NAME]   (CSV: closure,solid_fraction,reynolds,f)
//      build/bin/clog_drag --help
// =================================================================================================

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include <clog/core/error.hpp>  // clog::Error
#include <clog/drag.hpp>        // closures, make_drag_closure, drag_closure_names
#include <clog/io.hpp>          // CommandLine

using namespace clog;

// -------------------------------------------------------------------------------------------------
// Step 1: the command line. The solid fraction φ = 1 − φ_f is what the user thinks in; the closure
// takes the gas fraction.
// -------------------------------------------------------------------------------------------------
struct Options {
  std::string closure = "benyahia";
  double solid_fraction = 0.0;
  double reynolds = 0.0;
  bool table = false;
  bool closure_given = false;
};

Options parse(int argc, char** argv, bool& help) {
  Options o;
  io::CommandLine cli("clog_drag", "The friction factor f(Re_p, phi_f) of a drag closure (the paper's Eq. 5), "
                                   "for one (phi, Re_p) or as a CSV table.");
  cli.add("--closure", o.closure, "drag closure").choices(drag::drag_closure_names());
  // φ = 1 is no gas at all; the closures accept 0 <= φ < 1 (they check φ_f = 1 − φ themselves).
  cli.add("--solid-fraction", o.solid_fraction, "solid volume fraction phi = 1 - phi_f").range(0.0, 1.0);
  cli.add("--reynolds", o.reynolds, "particle Reynolds number Re_p").range(0.0, 1e6);
  cli.flag("--table", o.table, "a CSV table over phi and Re_p instead of one value");
  help = !cli.parse(argc, argv);
  if (help) return o;
  o.closure_given = cli.given("--closure");
  if (!o.table && !(cli.given("--solid-fraction") && cli.given("--reynolds")))  // a missing --reynolds became 0
    throw Error("clog_drag: give --solid-fraction PHI and --reynolds RE, or --table (run clog_drag --help)");
  if (o.table && (cli.given("--solid-fraction") || cli.given("--reynolds")))
    throw Error("clog_drag: --table covers its own grid of phi and Re_p: do not combine it with --solid-fraction or --reynolds");
  return o;
}

// -------------------------------------------------------------------------------------------------
// Step 2: one value. friction_factor() validates its input and throws clog::Error naming the
// parameter, the value and the range.
// -------------------------------------------------------------------------------------------------
void print_one(const Options& o) {
  const auto closure = drag::make_drag_closure(o.closure);
  const double f = closure->friction_factor(o.reynolds, 1.0 - o.solid_fraction);
  fmt::print("{:.10g}\n", f);
  const auto [re_lo, re_hi] = closure->valid_reynolds();
  const auto [phi_lo, phi_hi] = closure->valid_gas_fraction();
  if (o.reynolds < re_lo || o.reynolds > re_hi || 1.0 - o.solid_fraction < phi_lo ||
      1.0 - o.solid_fraction > phi_hi)
    std::fprintf(stderr,
                 "note: outside the range validated by %s (%g <= Re_p <= %g, %g <= phi_f <= %g)\n",
                 closure->reference().c_str(), re_lo, re_hi, phi_lo, phi_hi);
}

// -------------------------------------------------------------------------------------------------
// Step 3: the table. φ from 0 to 0.6 in steps of 0.05 and Re_p from 1e-2 to 1e3, 3 per decade,
// for every closure (or the one asked for). Expect f = 1 everywhere for stokes, and the dense
// closures to grow like 10 φ/φ_f (Carman–Kozeny) at low Re.
// -------------------------------------------------------------------------------------------------
void print_table(const Options& o) {
  std::vector<std::string_view> names;
  if (o.closure_given) names.push_back(o.closure);
  else names.assign(drag::drag_closure_names().begin(), drag::drag_closure_names().end());
  fmt::print("closure,solid_fraction,reynolds,friction_factor\n");
  for (auto name : names) {
    const auto closure = drag::make_drag_closure(name);
    for (int i = 0; i <= 12; ++i)
      for (int k = 0; k <= 15; ++k) {
        const double phi = 0.05 * i;
        const double re = std::pow(10.0, -2.0 + k / 3.0);
        fmt::print("{},{:.3g},{:.6g},{:.8g}\n", name, phi, re,
                   closure->friction_factor(re, 1.0 - phi));
      }
  }
}

int main(int argc, char** argv) try {
  bool help = false;
  const Options o = parse(argc, argv, help);
  if (help) return 0;
  if (o.table) print_table(o);
  else print_one(o);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
