#include "clog/contact/impact.hpp"

#include <algorithm>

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
  // may be the short neck-crossing time δ_C/v, so fewer would cut long contacts short).
  const double time_limit = t_touch + 1e4 * t_c;
  bool separating = false;
  while (touching() && sim.time() < time_limit) {
    sim.step();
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
