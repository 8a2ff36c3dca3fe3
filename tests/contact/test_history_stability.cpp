// Contact history through re-sorting and restarts, and hard cases that must stay finite and
// conserve momentum.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include <catch2/catch.hpp>
#include <clog/contact.hpp>
#include <clog/io.hpp>

using namespace clog;
using namespace clog::contact;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double r = 1e-6, rho = 2500.0;

// 64 adhesive spheres on a loose 4×4×4 lattice in a periodic box, with random velocities: they
// collide, stick, slide and roll on each other.
Simulation adhesive_cluster(int sort_every, double skin = 0.1 * r, std::uint64_t seed = 3) {
  const double spacing = 2.3 * r, L = 4 * spacing;
  const Domain d(Vec3::Zero(), Vec3(L, L, L), {true, true, true});
  ContactParams params;
  params.particles.surface_energy = 20e-3;
  params.max_impact_speed = 2.0;
  const ContactEffect probe(params);
  Simulation sim(d, {.time_step = probe.collision_time(r, rho) / 20, .neighbor_skin = skin,
                     .sort_every_builds = sort_every});
  Rng rng(seed);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const Vec3 v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        sim.add_particle({.position = Vec3(i, j, k) * spacing + Vec3::Constant(0.5 * spacing),
                          .velocity = 0.5 * v, .radius = r * rng.uniform(0.9, 1.1), .density = rho});
      }
  sim.add_effect<ContactEffect>(params);
  return sim;
}

std::map<std::uint64_t, Vec3> positions_by_id(const Simulation& sim) {
  std::map<std::uint64_t, Vec3> out;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    out[sim.particles().id()[i]] = sim.particles().position()[i];
  return out;
}

Vec3 momentum(const ParticleStore& p) {
  Vec3 P = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) P += p.mass()[i] * p.velocity()[i];
  return P;
}

}  // namespace

TEST_CASE("contact history survives re-sorting and rebuilds: the same trajectories either way") {
  // A wide skin rebuilds the list rarely and never re-sorts; a narrow one rebuilds ~6 times as
  // often and re-sorts the store at every rebuild. Had history been lost or mixed up at a
  // rebuild, the two would part by far more than round-off.
  auto plain = adhesive_cluster(0, 0.6 * r);
  auto sorted = adhesive_cluster(1, 0.1 * r);
  for (int s = 0; s < 6000; ++s) {
    plain.step();
    sorted.step();
  }
  CHECK(sorted.neighbors()->build_count() > 3 * plain.neighbors()->build_count());
  const auto& effect = static_cast<const ContactEffect&>(plain.effects()[0]);
  CHECK(effect.pair_contacts() > 20);                   // the cluster really is in contact
  CHECK(sorted.neighbors()->build_count() > 20);        // and was re-sorted many times
  const auto a = positions_by_id(plain), b = positions_by_id(sorted);
  double worst = 0.0;
  for (const auto& [id, x] : a) worst = std::max(worst, plain.domain().displacement(x, b.at(id)).norm());
  // Only the summation order differs (round-off); a lost or mixed-up spring would change the
  // tangential forces by O(F_S) and the positions by far more than 1e-6 r.
  CHECK(worst < 1e-6 * r);
}

TEST_CASE("a restart with active contacts continues bit for bit") {
  auto reference = adhesive_cluster(3);
  for (int s = 0; s < 3000; ++s) reference.step();
  auto before = adhesive_cluster(3);
  for (int s = 0; s < 1500; ++s) before.step();
  const auto path = std::filesystem::temp_directory_path() / "clog_contact_restart.ckpt";
  io::write_checkpoint(path, before);
  auto restarted = adhesive_cluster(3);
  io::read_checkpoint(path, restarted);
  for (int s = 0; s < 1500; ++s) restarted.step();
  const auto x = reference.particles().position(), y = restarted.particles().position();
  REQUIRE(x.size() == y.size());
  CHECK(std::memcmp(x.data(), y.data(), x.size_bytes()) == 0);
  const auto w = reference.particles().angular_velocity(), u = restarted.particles().angular_velocity();
  CHECK(std::memcmp(w.data(), u.data(), w.size_bytes()) == 0);
}

TEST_CASE("hard cases stay finite and conserve momentum") {
  ContactParams params;
  params.particles.surface_energy = 30e-3;  // the strongest adhesion of Table I
  SECTION("10 m/s head-on and grazing impacts") {
    for (double offset : {0.0, 0.9, 0.999}) {  // impact parameter / (r_i + r_j)
      params.max_impact_speed = 10.0;
      const Domain d(Vec3::Constant(-20 * r), Vec3::Constant(20 * r), {false, false, false});
      const ContactEffect probe(params);
      Simulation sim(d, {.time_step = probe.collision_time(r, rho) / 20, .neighbor_skin = 0.5 * r});
      sim.add_particle({.position = Vec3(-1.2 * r, 0, 0), .velocity = Vec3(5, 0, 0), .radius = r, .density = rho});
      sim.add_particle({.position = Vec3(1.2 * r, 2 * r * offset, 0), .velocity = Vec3(-5, 0, 0), .radius = r, .density = rho});
      sim.add_effect<ContactEffect>(params);
      for (int s = 0; s < 4000; ++s) sim.step();
      const Vec3 P = momentum(sim.particles());
      const double scale = sim.particles().mass()[0] * 5.0;
      INFO("offset " << offset);
      CHECK(P.norm() < 1e-12 * scale);  // Newton's third law pair by pair
      for (const auto& v : sim.particles().velocity()) CHECK(v.allFinite());
    }
  }
  SECTION("a chain of 50 adhesive spheres compressed, then pulled apart") {
    params.max_impact_speed = 1.0;
    const Domain d(Vec3(-200 * r, -5 * r, -5 * r), Vec3(200 * r, 5 * r, 5 * r), {false, true, true});
    const ContactEffect probe(params);
    Simulation sim(d, {.time_step = probe.collision_time(r, rho) / 20, .neighbor_skin = 0.2 * r});
    const auto c = contact_constants(combine(params.particles, r, 1, params.particles, r, 1), params.laws);
    const double delta0 = 2.0 / 3.0 * cbrt6 * c.critical_overlap;  // zero-load overlap
    for (int i = 0; i < 50; ++i) {
      const double v = i == 0 ? 0.5 : i == 49 ? -0.5 : 0.0;  // ends driven inwards
      sim.add_particle({.position = Vec3((i - 24.5) * (2 * r - delta0), 0, 0), .velocity = Vec3(v, 0, 0),
                        .radius = r, .density = rho});
    }
    sim.add_effect<ContactEffect>(params);
    for (int s = 0; s < 3000; ++s) sim.step();
    sim.particles().velocity()[0] = Vec3(-1, 0, 0);  // now pull the ends apart
    sim.particles().velocity()[49] = Vec3(1, 0, 0);
    for (int s = 0; s < 3000; ++s) sim.step();
    CHECK(momentum(sim.particles()).norm() < 1e-12 * sim.particles().mass()[0]);
    for (const auto& x : sim.particles().position()) CHECK(x.allFinite());
  }
  SECTION("a contact across a periodic seam equals the same contact inside the box") {
    auto collide = [&](double y0) {
      const Domain d(Vec3(-10 * r, 0, -10 * r), Vec3(10 * r, 8 * r, 10 * r), {false, true, false});
      params.max_impact_speed = 1.0;
      const ContactEffect probe(params);
      Simulation sim(d, {.time_step = probe.collision_time(r, rho) / 20, .neighbor_skin = 0.5 * r});
      // Two spheres approaching along y, centred on y0 (on the seam when y0 = 0).
      sim.add_particle({.position = Vec3(0, y0 - 1.1 * r, 0), .velocity = Vec3(0, 1, 0), .radius = r, .density = rho});
      sim.add_particle({.position = Vec3(0, y0 + 1.1 * r, 0), .velocity = Vec3(0, -1, 0), .radius = r, .density = rho});
      sim.add_effect<ContactEffect>(params);
      for (int s = 0; s < 3000; ++s) sim.step();
      const auto& p = sim.particles();  // indices may have been re-sorted: find id 1
      return p.velocity()[p.id()[0] == 1 ? 0 : 1][1];
    };
    const double seam = collide(0.0), inside = collide(4 * r);
    CHECK(std::isfinite(seam));
    CHECK(seam == Approx(inside).epsilon(1e-9));
  }
}

TEST_CASE("impacts on a fiber across the periodic seam rebound with the target e") {
  // The paper's fiber: a CylinderWall along z on the y = 0 seam of a domain periodic in y and z.
  // A sphere approaching from y < 0 (i.e. from y = Y − ...) meets the fiber's image; without
  // adhesion the Hertz restitution does not depend on the curvature, so e_out = e within 2%.
  ContactParams params;
  params.particles.surface_energy = params.walls.surface_energy = 0.0;
  params.max_impact_speed = 0.5;
  const double rf = 10 * r;
  const Domain d(Vec3::Zero(), Vec3(300 * r, 30 * r, 40 * r), {false, true, true});
  const ContactEffect probe(params);
  Simulation sim(d, {.time_step = probe.collision_time(r, rho) / 20, .neighbor_skin = 0.5 * r});
  sim.add_wall(std::make_unique<CylinderWall>(Vec3(100 * r, 0, 0), Vec3(0, 0, 1), rf));
  // Head-on towards the axis, along +y, starting just below the seam (at y = 30 r − …).
  sim.add_particle({.position = Vec3(100 * r, 30 * r - rf - 1.2 * r, 7 * r), .velocity = Vec3(0, 0.5, 0),
                    .radius = r, .density = rho});
  sim.add_effect<ContactEffect>(params);
  const auto& fiber = *sim.walls()[0];
  for (int s = 0; s < 20000; ++s) {  // until it has rebounded and left the contact
    sim.step();
    const auto& p = sim.particles();
    if (p.velocity()[0][1] < 0 && fiber.proximity(p.position()[0], d).distance > 1.05 * r) break;
  }
  const Vec3 v = sim.particles().velocity()[0];
  CHECK(v.allFinite());
  CHECK(-v[1] / 0.5 == Approx(0.7).epsilon(0.02));
  CHECK(std::abs(v[0]) < 1e-9);  // head-on: no sideways kick
}
