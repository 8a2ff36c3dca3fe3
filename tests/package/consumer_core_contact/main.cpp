// Uses clog::core and clog::contact only: one JKR impact of two equal spheres through the full
// engine (Simulation + ContactEffect), as examples/02_collision does it.
#include <cmath>
#include <cstdio>
#include <exception>

#include <clog/contact.hpp>

int main() try {
  clog::contact::ImpactSetup setup;  // the paper's material (Table I), r = 1 μm, 1 m/s head-on
  const clog::contact::ImpactResult r = clog::contact::simulate_impact(setup);
  std::printf("restitution %.4f, contact time %.3g s, stuck %d\n", r.restitution, r.contact_time, int(r.stuck));
  // Any impact has a finite, positive contact time and a restitution in [0, 1].
  const bool ok = std::isfinite(r.contact_time) && r.contact_time > 0 && r.restitution >= 0 && r.restitution <= 1;
  if (ok) std::printf("consumer ok: core and contact\n");
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
