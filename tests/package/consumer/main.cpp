// Uses the installed headers and libraries the way the README shows: composes a small scene with
// a fiber, an inlet and a user-written effect, runs it and writes ParaView output and a checkpoint.
#include <cstdio>
#include <exception>

#include <clog/core.hpp>
#include <clog/io.hpp>

// A user-defined effect: Stokes drag towards a uniform gas velocity U (F = 6πμr (U − v)).
class MyDrag final : public clog::Effect {
 public:
  MyDrag(double viscosity, clog::Vec3 gas_velocity) : mu_(viscosity), u_(gas_velocity) {}
  std::string name() const override { return "my drag"; }
  void add_forces(const clog::StepContext&, const clog::ParticleStore& p,
                  clog::ForceSink sink) override {
    for (std::size_t i = 0; i < p.size(); ++i)
      sink.force[i] += 6 * clog::units::pi * mu_ * p.radius()[i] * (u_ - p.velocity()[i]);
  }

 private:
  double mu_;
  clog::Vec3 u_;
};

int main(int argc, char** argv) try {
  // --- the README's snippet ---
  clog::Domain domain({0, 0, 0}, {300e-6, 30e-6, 40e-6}, {false, true, true});  // m; periodic y, z
  clog::Simulation sim(domain, {.time_step = 4e-7, .neighbor_skin = 1e-6});     // s, m
  sim.add_wall(std::make_unique<clog::CylinderWall>(clog::Vec3(100e-6, 0, 0), clog::Vec3(0, 0, 1), 10e-6));
  sim.add_effect<MyDrag>(1.79e-5, clog::Vec3(0.1, 0, 0));
  sim.set_inlet({.volume_fraction = 0.005, .velocity = {0.1, 0, 0},
                 .radius_min = 1e-6, .radius_max = 1e-6, .density = 2500});
  clog::ProgressReporter progress(2e-4, clog::ProgressReporter::Mode::off);
  sim.run_until(2e-4, &progress);
  // --- end of the snippet ---
  const std::string out = argc > 1 ? argv[1] : ".";
  clog::io::write_checkpoint(out + "/run.ckpt", sim);
  clog::io::ParticleSeriesWriter series(out, "consumer");
  series.write(sim.particles(), sim.time());
  sim.timers().print(stdout);
  std::printf("consumer ok: %zu particles\n", sim.particles().size());
  return sim.particles().size() > 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
