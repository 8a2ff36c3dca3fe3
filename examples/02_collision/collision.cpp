// =================================================================================================
// Example 02 — a binary collision of adhesive microspheres (JKR contact with damping)
// =================================================================================================
//
// What this example shows
// -----------------------
// The contact law of the paper (Eqs. 6–8) at work in its simplest setting: two equal spheres
// meeting head-on (or one sphere hitting a flat wall of the same material, --wall). At low speed
// adhesion captures the sphere; above a critical speed it rebounds, with an effective restitution
// coefficient that rises from 0 towards the material's e as the speed grows and adhesion matters
// less (Thornton & Ning 1998; Marshall 2009, Fig. 4).
//
// Each impact runs through the full engine: a clog::Simulation with a clog::contact::ContactEffect
// (clog::contact::simulate_impact does the bookkeeping), with the time step derived from the
// collision time of the contact.
//
// Builds on: 01_frozen_capture (scene composition). Expected output: README.md beside this file.
//
// Run: build/bin/clog_collision [--radius 1e-6] [--density 2500] [--youngs-modulus 2e8]
//        [--poisson 0.33] [--restitution 0.7] [--friction 0.3] [--surface-energy 0.01] [--wall]
//        [--normal-model jkr|dmt|hertz] (--velocity V | --sweep VMIN VMAX N) [--find-sticking-velocity]
//        (--help: every option with its range)
// Output: CSV on stdout, header v_in,v_out,e_eff,contact_time,max_tensile_force,stuck (SI).
// =================================================================================================

#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include <clog/contact.hpp>  // ImpactSetup, simulate_impact, Material
#include <clog/core.hpp>     // clog::Error and the input checks
#include <clog/io.hpp>       // CommandLine

using namespace clog;
using namespace clog::contact;

namespace {

// Step 1: the command line. Defaults: Table I of the paper, r_p = 1 μm, γ = 10 mJ/m².
struct Options {
  ImpactSetup impact;
  double v_min = 0.0, v_max = 0.0;
  int count = 0;             // > 0: a sweep of `count` log-spaced speeds
  bool find_sticking = false;
  bool single = false;       // one impact at --velocity
};

Options parse(int argc, char** argv, bool& help) {
  Options o;
  o.impact.material.surface_energy = 10e-3;
  Material& m = o.impact.material;
  io::CommandLine cli("clog_collision", "A binary collision of adhesive microspheres (JKR contact with damping): "
                                        "rebound speed, effective restitution and sticking (CSV on stdout).");
  cli.add("--radius", o.impact.radius, "sphere radius, m").range(0.0, 1.0).above(0.0);
  cli.add("--density", o.impact.density, "sphere density, kg/m3").range(0.0, 1e5).above(0.0);
  cli.add("--youngs-modulus", m.youngs_modulus, "Young's modulus E, Pa").range(0.0, 1e13).above(0.0);
  cli.add("--poisson", m.poisson_ratio, "Poisson's ratio").range(0.0, 0.5);
  cli.add("--restitution", m.restitution, "the material's coefficient of restitution e").range(0.0, 1.0).above(0.0);
  cli.add("--friction", m.friction, "friction coefficient").range(0.0, 10.0);
  cli.add("--surface-energy", m.surface_energy, "surface energy gamma, J/m2 (0: no adhesion)").range(0.0, 10.0);
  cli.flag("--wall", o.impact.wall, "one sphere hits a flat wall of the same material");
  std::string normal_model = "jkr";
  cli.add("--normal-model", normal_model, "normal contact model (dmt and hertz without the rolling law: a head-on "
                                          "impact does not roll)").choices({"jkr", "dmt", "hertz"});
  cli.add("--velocity", o.impact.speed, "one impact at this approach speed, m/s").range(0.0, 1e4).above(0.0);
  cli.add_reals("--sweep", 3, "N log-spaced impact speeds from VMIN to VMAX, m/s", [&](const std::vector<double>& v) {
       o.v_min = v[0], o.v_max = v[1];
       require_positive("clog_collision: option --sweep", "VMIN", o.v_min);
       if (!(o.v_max > o.v_min)) throw_out_of_range("clog_collision: option --sweep", "VMAX", o.v_max, "> VMIN");
       if (!(v[2] >= 1 && v[2] <= 100000 && v[2] == std::floor(v[2])))  // "--sweep 0.1 1 2.7" was truncated
         throw Error(fmt::format("clog_collision: option --sweep: N = {} is out of range (valid: an integer in [1, 100000])", v[2]));
       o.count = int(v[2]);
     }).metavar("VMIN VMAX N");
  cli.flag("--find-sticking-velocity", o.find_sticking, "bisect for the speed below which the spheres stick");
  help = !cli.parse(argc, argv);
  if (help) return o;
  o.impact.laws.normal = normal_model_from_name(normal_model, "option --normal-model");
  if (o.impact.laws.normal != NormalModel::jkr) o.impact.laws.rolling = RollingModel::none;
  o.impact.material.validate("clog_collision");
  if (cli.given("--velocity") && cli.given("--sweep")) throw Error("clog_collision: give --velocity V or --sweep VMIN VMAX N, not both");
  if (!cli.given("--velocity") && !cli.given("--sweep") && !o.find_sticking)
    throw Error("clog_collision: give --velocity V, --sweep VMIN VMAX N or --find-sticking-velocity (run clog_collision --help)");
  o.single = cli.given("--velocity");
  return o;
}

// Step 2: one impact, one CSV row.
void print_row(const ImpactResult& r, double v_in) {
  fmt::print("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", v_in, r.rebound_speed, r.restitution,
             r.contact_time, r.max_tensile_force, r.stuck ? 1 : 0);
}

// Step 3: the sticking velocity, by bisection on "captured or not" between 1 mm/s and 100 m/s
// (or the fastest impact below 100 m/s that the contact model accepts, see simulate_impact);
// 0 if not captured even at 1 mm/s, infinity if captured at every speed of the range.
struct Sticking {
  double velocity, upper_end;
};
Sticking sticking_velocity(ImpactSetup s) {
  double lo = 1e-3, hi = 100.0;
  s.speed = lo;
  if (!simulate_impact(s).stuck) return {0.0, hi};  // never sticks in the range
  for (;;) {  // the upper end: halved while the impact there is outside the contact model
    s.speed = hi;
    try {
      if (simulate_impact(s).stuck) return {std::numeric_limits<double>::infinity(), hi};
      break;
    } catch (const Error&) {
      if ((hi *= 0.5) < 2 * lo) throw;
    }
  }
  const double upper_end = hi;
  for (int k = 0; k < 30; ++k) {
    s.speed = std::sqrt(lo * hi);
    (simulate_impact(s).stuck ? lo : hi) = s.speed;
  }
  return {std::sqrt(lo * hi), upper_end};
}

}  // namespace

int main(int argc, char** argv) try {
  bool help = false;
  const Options o = parse(argc, argv, help);
  if (help) return 0;
  fmt::print("v_in,v_out,e_eff,contact_time,max_tensile_force,stuck\n");
  if (o.count > 0) {
    for (int k = 0; k < o.count; ++k) {
      ImpactSetup s = o.impact;
      s.speed = o.count == 1 ? o.v_min : o.v_min * std::pow(o.v_max / o.v_min, double(k) / (o.count - 1));
      print_row(simulate_impact(s), s.speed);
    }
  } else if (o.single) {
    print_row(simulate_impact(o.impact), o.impact.speed);
  }
  if (o.find_sticking) {
    const Sticking v = sticking_velocity(o.impact);
    if (v.velocity == 0.0) fmt::print("# not captured even at 1 mm/s, the low end of the search\n");
    if (std::isinf(v.velocity))
      fmt::print("# captured at every speed up to {:.3g} m/s, the high end of the search{}\n", v.upper_end,
                 v.upper_end < 100.0 ? " (faster impacts are outside the contact model)" : "");
    fmt::print("v_stick,{:.6g}\n", v.velocity);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
