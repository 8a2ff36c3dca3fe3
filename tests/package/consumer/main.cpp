// Uses the installed headers and libraries: composes a tiny scene and writes ParaView output.
#include <cstdio>
#include <exception>

#include <clog/core.hpp>
#include <clog/io.hpp>

int main(int argc, char** argv) try {
  clog::Simulation sim(clog::Domain(clog::Vec3::Zero(), clog::Vec3(1e-4, 1e-4, 1e-4),
                                    {true, true, true}),
                       {.time_step = 1e-6});
  for (int i = 0; i < 3; ++i) {
    clog::NewParticle p;
    p.position = clog::Vec3(2e-5 * (i + 1), 5e-5, 5e-5);
    p.velocity = clog::Vec3(0.01, 0, 0);
    p.radius = 1e-6;
    p.density = 2500;
    sim.add_particle(p);
  }
  sim.run_until(1e-4);
  clog::io::ParticleSeriesWriter out(argc > 1 ? argv[1] : ".", "consumer");
  out.write(sim.particles(), sim.time());
  std::printf("consumer ok: %zu particles\n", sim.particles().size());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
