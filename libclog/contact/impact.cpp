#include "clog/contact/impact.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "clog/contact/jkr.hpp"
#include "clog/core/error.hpp"
#include "clog/core/simulation.hpp"

namespace clog::contact {

ImpactResult simulate_impact(const ImpactSetup& s) {
  require_positive("simulate_impact", "radius", s.radius);
  require_positive("simulate_impact", "density", s.density);
  require_positive("simulate_impact", "speed", s.speed);
  const double r = s.radius;
  // Start a tenth of a radius apart; open box large enough for the rebound.
  const Domain domain(Vec3(-20 * r, -4 * r, -4 * r), Vec3(20 * r, 4 * r, 4 * r), {false, false, false});
  ContactParams params;
  params.particles = params.walls = s.material;
  params.laws = s.laws;
  params.max_impact_speed = s.speed;
  params.safety_factor = s.safety_factor;
  const ContactEffect probe(params);
  const double t_c = probe.collision_time(r, s.density);
  // The Hertz impact (Johnson 1985, §11.4) of the pair, or of the sphere on a wall of the same
  // material: E* = E/(2(1 − ν²)) for both; R* = r/2, m* = m/2 (pair) or R* = r, m* = m (wall).
  const double mass = 4.0 / 3.0 * pi * r * r * r * s.density;
  const double m_eff = s.wall ? mass : 0.5 * mass, r_eff = s.wall ? r : 0.5 * r;
  const double e_eff = s.material.youngs_modulus / (2.0 * (1.0 - s.material.poisson_ratio * s.material.poisson_ratio));
  const double hertz_duration = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * s.speed), 0.2);
  const double hertz_overlap = std::pow(15.0 * m_eff * s.speed * s.speed / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
  // Hertz, JKR and DMT are small-strain laws (contact radius a = √(R δ) ≪ R, accurate for δ ≪ r); at
  // an overlap of one radius a sphere's centre reaches the wall, and beyond it the bodies pass
  // through each other. Such an impact is refused rather than reported as a pass-through.
  constexpr double max_overlap_ratio = 1.0;
  auto refuse = [&](double overlap, const char* what) {
    throw Error(fmt::format("simulate_impact: at {} m/s the {} overlap is {:.3g} of the radius (valid: <= {}): the "
                            "impact is outside the small-strain contact model (Hertz, JKR, DMT); lower the speed or "
                            "raise the Young's modulus",
                            s.speed, what, overlap / r, max_overlap_ratio));
  };
  if (hertz_overlap > max_overlap_ratio * r) refuse(hertz_overlap, "Hertz estimate of the largest");

  ImpactResult out;
  out.time_step = t_c / s.safety_factor;
  Simulation sim(domain, {.time_step = out.time_step, .neighbor_skin = 0.5 * r, .sort_every_builds = 0});
  const double gap = 0.05 * r;
  if (s.wall) {
    sim.add_wall(std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(1, 0, 0)));
    sim.add_particle({.position = Vec3(r + gap, 0, 0), .velocity = Vec3(-s.speed, 0, 0),
                      .radius = r, .density = s.density});
  } else {
    sim.add_particle({.position = Vec3(-r - 0.5 * gap, 0, 0), .velocity = Vec3(0.5 * s.speed, 0, 0),
                      .radius = r, .density = s.density});
    sim.add_particle({.position = Vec3(r + 0.5 * gap, 0, 0), .velocity = Vec3(-0.5 * s.speed, 0, 0),
                      .radius = r, .density = s.density});
  }
  const auto& effect = static_cast<const ContactEffect&>(sim.add_effect<ContactEffect>(params));
  auto touching = [&] { return effect.pair_contacts() + effect.wall_contacts() > 0; };
  auto relative_speed = [&] {  // > 0: separating
    const auto v = sim.particles().velocity();
    return s.wall ? v[0][0] : v[1][0] - v[0][0];
  };

  // Approach: free flight until the contact forms.
  const double approach_limit = 10.0 * gap / s.speed;
  while (!touching() && sim.time() < approach_limit) sim.step();
  if (!touching()) throw Error("simulate_impact: the bodies never touched");
  const double t_touch = sim.time();
  // In contact until the neck breaks. The sphere is captured when, still attached, it turns back
  // towards the other body after having started to separate: it is then bound in the adhesive
  // well (Thornton & Ning 1998). A time limit catches anything slower: 10⁴ collision times (t_c
  // may be the short neck-crossing time δ_C/v, so fewer would cut long contacts short) and at
  // least 100 Hertz durations (a large sphere's t_c is the neck time, far below its impact's).
  const double time_limit = t_touch + std::max(1e4 * t_c, 100.0 * hertz_duration);
  auto overlap = [&] {
    const auto x = sim.particles().position();
    return s.wall ? r - x[0][0] : 2.0 * r - (x[1][0] - x[0][0]);
  };
  bool separating = false;
  while (touching() && sim.time() < time_limit) {
    sim.step();
    if (overlap() > max_overlap_ratio * r) refuse(overlap(), "reached");
    // Attractive force on the moving sphere: along −x for the wall case and for sphere 1.
    const double f = s.wall ? sim.particles().force()[0][0] : sim.particles().force()[1][0];
    out.max_tensile_force = std::max(out.max_tensile_force, -f);
    if (relative_speed() > 0.0) separating = true;
    else if (separating && touching()) break;  // turned back while attached: captured
  }
  out.contact_time = sim.time() - t_touch;
  out.stuck = touching();
  out.rebound_speed = out.stuck ? 0.0 : std::max(0.0, relative_speed());
  out.restitution = out.rebound_speed / s.speed;
  return out;
}

}  // namespace clog::contact
