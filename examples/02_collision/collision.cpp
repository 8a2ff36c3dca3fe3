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
// Output: CSV on stdout, header v_in,v_out,e_eff,contact_time,max_tensile_force,stuck (SI).
// =================================================================================================

#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include <clog/contact.hpp>  // ImpactSetup, simulate_impact, Material
#include <clog/core.hpp>     // clog::Error and the input checks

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

double number(std::string_view key, std::string_view s) {
  double d = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
  if (ec != std::errc() || end != s.data() + s.size())
    throw Error(fmt::format("option {}: '{}' is not a number", key, s));
  return d;
}

Options parse(int argc, char** argv) {
  Options o;
  o.impact.material.surface_energy = 10e-3;
  bool speed_given = false;
  for (int a = 1; a < argc; ++a) {
    const std::string_view key = argv[a];
    auto value = [&] {
      if (a + 1 >= argc) throw Error(fmt::format("option {} needs a value", key));
      return number(key, argv[++a]);
    };
    Material& m = o.impact.material;
    if (key == "--radius") o.impact.radius = value();
    else if (key == "--density") o.impact.density = value();
    else if (key == "--youngs-modulus") m.youngs_modulus = value();
    else if (key == "--poisson") m.poisson_ratio = value();
    else if (key == "--restitution") m.restitution = value();
    else if (key == "--friction") m.friction = value();
    else if (key == "--surface-energy") m.surface_energy = value();
    else if (key == "--wall") o.impact.wall = true;
    else if (key == "--normal-model") {  // dmt and hertz have no rolling law: a head-on impact does not roll
      if (a + 1 >= argc) throw Error(fmt::format("option {} needs a value", key));
      o.impact.laws.normal = normal_model_from_name(argv[++a], "option --normal-model");
      if (o.impact.laws.normal != NormalModel::jkr) o.impact.laws.rolling = RollingModel::none;
    }
    else if (key == "--velocity") o.impact.speed = value(), speed_given = true;
    else if (key == "--sweep") {
      o.v_min = value();
      o.v_max = value();
      o.count = int(value());
      require_positive("--sweep", "VMIN", o.v_min);
      if (!(o.v_max > o.v_min)) throw_out_of_range("--sweep", "VMAX", o.v_max, "> VMIN");
      require_in_range("--sweep", "N", o.count, 1, 100000);
      speed_given = true;
    } else if (key == "--find-sticking-velocity") o.find_sticking = true;
    else throw Error(fmt::format("unknown option '{}' (see the header of collision.cpp)", key));
  }
  o.impact.material.validate("clog_collision");
  if (!speed_given && !o.find_sticking) throw Error("give --velocity V or --sweep VMIN VMAX N");
  require_positive("--velocity", "velocity (m/s)", o.impact.speed);
  require_finite("--velocity", "velocity (m/s)", o.impact.speed);
  o.single = speed_given && o.count == 0;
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
  const Options o = parse(argc, argv);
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
