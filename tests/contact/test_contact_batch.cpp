// The pair loop evaluates its contacts several at a time (libclog/contact/contact_batch.hpp: four
// per AVX2 register, the kernel's branches as masks). Each contact must come out as
// evaluate_contact gives it alone: isolated pairs in every state the kernel distinguishes (new and
// old contacts, compressed and tensile necks, sticking and slipping sliders, twist and rolling at
// and below their limits, springs off the tangent plane of a turned normal), in a number that
// leaves a partly filled last batch. The reference is the one-lane kernel (evaluate_contact), whose
// physics the other suites check against closed forms (test_jkr: JKR force and pull-off;
// test_resistance: the sliders' limits; test_impacts: restitution); this test checks what the
// lanes add, that a lane's masks and selects give it exactly its own branch.
#include <array>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/contact.hpp>
#include <clog/core.hpp>

using namespace clog;
using namespace clog::contact;

namespace {

struct Case {
  const char* name;
  ContactLaws laws;
};

// One isolated pair: particles 2p and 2p + 1, with the history its contact starts from.
struct PairSetup {
  bool has_history;
  ContactState history;
};

}  // namespace

TEST_CASE(
    "the batched pair loop gives every contact the force, torques and history of evaluate_contact "
    "alone") {
  const Case cases[] = {
      {"JKR, all laws", ContactLaws{}},
      {"JKR, no twisting or rolling",
       {.twisting = TwistingModel::none, .rolling = RollingModel::none}},
      {"Hertz", {.normal = NormalModel::hertz, .rolling = RollingModel::none}},
      {"DMT", {.normal = NormalModel::dmt, .rolling = RollingModel::none}},
  };
  for (const Case& test : cases) {
    SECTION(test.name) {
      const Material mat{.youngs_modulus = 2e8,
                         .poisson_ratio = 0.33,
                         .restitution = 0.7,
                         .friction = 0.3,
                         .surface_energy = 10e-3,
                         .rolling_angle = 0.01};
      const double rp = 1e-6, rho = 2500.0, dt = 2e-9;
      const int pairs = 67;  // not a multiple of any lane width: the last batch is partly filled
      const Domain domain(Vec3::Zero(), Vec3(pairs * 10 * rp, 10 * rp, 10 * rp),
                          {false, false, false});
      ParticleStore p;
      p.enable(OptionalField::torque);
      Rng rng(11);
      const auto random_unit = [&] {
        const Vec3 u(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        return Vec3(u.normalized());
      };
      std::vector<PairSetup> setups;
      for (int q = 0; q < pairs; ++q) {
        const double ri = rp * rng.uniform(0.9, 1.1), rj = rp * rng.uniform(0.9, 1.1);
        const double mi = 4.0 / 3.0 * pi * ri * ri * ri * rho,
                     mj = 4.0 / 3.0 * pi * rj * rj * rj * rho;
        const ContactConstants c = contact_constants(combine(mat, ri, mi, mat, rj, mj), test.laws);
        // Overlaps from the tensile end of the JKR neck (δ_C; for Hertz and DMT a gap, where the
        // contact ends) to a strong compression; a quarter are new contacts (no history).
        const double scale = c.critical_overlap > 0.0 ? c.critical_overlap : 1e-3 * rp;
        const bool has_history = q % 4 != 0;
        const double overlap =
            has_history ? scale * rng.uniform(-0.95, 30.0) : scale * rng.uniform(0.0, 30.0);
        const Vec3 n = random_unit();
        const Vec3 xi = Vec3(5.0 * rp + 10.0 * rp * q, 5.0 * rp, 5.0 * rp);
        const Vec3 xj = xi - (ri + rj - overlap) * n;
        // Speeds and spins from gentle to violent, so that some sliders hold and some slip.
        const double speed = std::pow(10.0, rng.uniform(-4, 0)),
                     spin = std::pow(10.0, rng.uniform(2, 6));
        p.add({.position = xi,
               .velocity = speed * random_unit(),
               .angular_velocity = spin * random_unit(),
               .radius = ri,
               .density = rho});
        p.add({.position = xj,
               .velocity = speed * random_unit(),
               .angular_velocity = spin * random_unit(),
               .radius = rj,
               .density = rho});
        // Springs of 0 … 3 times their limits (twist: 0 … 0.1 rad, ~0 … 4 times its limit here), in
        // the tangent plane or, for every other pair, off it (a normal that turned).
        const double F_crit = c.friction * c.pull_off_force + 1e-9,
                     k_T = 8.0 * c.shear_modulus * std::max(c.a0, 1e-8);
        const auto spring = [&](double length) {
          const Vec3 u = random_unit();
          return Vec3(length * (q % 2 ? u : Vec3((u - u.dot(n) * n).normalized())));
        };
        ContactState h;
        h.sliding = spring(rng.uniform(0.0, 3.0) * F_crit / k_T);
        h.rolling = spring(rng.uniform(0.0, 3.0) * c.rolling_limit);
        h.twisting = rng.uniform(-0.1, 0.1);
        h.contact_radius_root =
            q % 8 == 1 ? 0.0 : std::sqrt(rng.uniform(0.35, 2.0));  // some with no guess
        setups.push_back({has_history, h});
      }
      NeighborList list(0.5 * rp);
      list.build(p, domain);

      // The history, as ContactEffect::save_state writes it: the pairs' ids (lo, hi), their states
      // (ContactState: sliding, rolling, twisting, s as 8 doubles), then the wall contacts (none).
      BinaryWriter out;
      out.write_tag("contact history");
      std::vector<std::array<std::uint64_t, 2>> keys;
      std::vector<std::array<double, 8>> states;
      const auto flat = [](const ContactState& s) {
        return std::array<double, 8>{s.sliding[0], s.sliding[1],         s.sliding[2],
                                     s.rolling[0], s.rolling[1],         s.rolling[2],
                                     s.twisting,   s.contact_radius_root};
      };
      for (int q = 0; q < pairs; ++q)
        if (setups[q].has_history) {
          keys.push_back({p.id()[2 * q], p.id()[2 * q + 1]});
          states.push_back(flat(setups[q].history));
        }
      out.write_array(std::span<const std::array<std::uint64_t, 2>>(keys));
      out.write_array(std::span<const std::array<double, 8>>(states));
      out.write_array(std::span<const std::uint64_t>());
      out.write_array(std::span<const std::array<double, 8>>());

      ContactEffect effect(
          {.particles = mat, .walls = mat, .laws = test.laws, .max_impact_speed = 1.0});
      BinaryReader in(out.bytes());
      effect.load_state(in);
      const std::size_t n = p.size();
      std::vector<Vec3> force(n, Vec3::Zero()), torque(n, Vec3::Zero());
      const std::vector<std::shared_ptr<const Wall>> walls;
      effect.add_forces(StepContext{domain, &list, walls, 0.0, dt, 0}, p, {force, torque});

      // The reference: evaluate_contact of each pair alone, in the list's orientation (i before j).
      std::vector<Vec3> force_ref(n, Vec3::Zero()), torque_ref(n, Vec3::Zero());
      std::vector<std::array<double, 8>> history_ref(pairs);
      std::vector<bool> touching(pairs, false);
      std::size_t contacts = 0;
      const auto x = p.position();
      const auto v = p.velocity();
      const auto w = p.angular_velocity();
      const auto r = p.radius();
      const auto m = p.mass();
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k) {
          const std::uint32_t j = list.neighbors()[k];
          const std::size_t q = std::min(i, std::size_t(j)) / 2;
          REQUIRE(std::max(i, std::size_t(j)) / 2 == q);  // the pairs are isolated
          const ContactConstants c =
              contact_constants(combine(mat, r[i], m[i], mat, r[j], m[j]), test.laws);
          const Vec3 d = domain.displacement(x[i], x[j]);
          const double overlap = r[i] + r[j] - d.norm();
          if (!in_contact(overlap, setups[q].has_history, c)) continue;
          ContactState state = setups[q].has_history ? setups[q].history : ContactState{};
          const ContactResult res = evaluate_contact(
              c, test.laws, {d / d.norm(), overlap, v[i] - v[j], w[i], w[j], r[i], r[j]}, state,
              dt);
          force_ref[i] += res.force;
          force_ref[j] -= res.force;
          torque_ref[i] += res.torque_i;
          torque_ref[j] += res.torque_j;
          history_ref[q] = flat(state);
          touching[q] = true;
          ++contacts;
        }
      CHECK(effect.pair_contacts() == contacts);
      REQUIRE(contacts >= 40);  // most of the pairs touch: the batches are mostly full

      // The same arithmetic lane by lane; only the compiler's fusing of multiply-adds may differ
      // between the vector and the scalar code (last bits): 1e-12 of the pair's force scale
      // (its force, or F_C where the JKR force cancels to nothing near â = 1).
      for (int q = 0; q < pairs; ++q) {
        const std::size_t i = 2 * q;
        const ContactConstants c =
            contact_constants(combine(mat, r[i], m[i], mat, r[i + 1], m[i + 1]), test.laws);
        const double f_scale = force_ref[i].norm() + c.pull_off_force + 1e-30;
        const double t_scale =
            (torque_ref[i].norm() + torque_ref[i + 1].norm()) + c.pull_off_force * rp + 1e-36;
        INFO("pair " << q << ", force " << force_ref[i].transpose() << " N");
        CHECK((force[i] - force_ref[i]).norm() <= 1e-12 * f_scale);
        CHECK((force[i + 1] - force_ref[i + 1]).norm() <= 1e-12 * f_scale);
        CHECK((torque[i] - torque_ref[i]).norm() <= 1e-12 * t_scale);
        CHECK((torque[i + 1] - torque_ref[i + 1]).norm() <= 1e-12 * t_scale);
      }

      // The advanced history, as the effect saves it, against the reference's states.
      BinaryWriter saved;
      effect.save_state(saved);
      BinaryReader back(saved.bytes());
      back.expect_tag("contact history");
      std::vector<std::array<std::uint64_t, 2>> saved_keys;
      std::vector<std::array<double, 8>> saved_states;
      back.read_array(saved_keys);
      back.read_array(saved_states);
      std::size_t expected = 0;
      for (int q = 0; q < pairs; ++q) expected += touching[q];
      REQUIRE(saved_keys.size() == expected);
      for (std::size_t s = 0; s < saved_keys.size(); ++s) {
        const std::size_t q =
            std::size_t(saved_keys[s][0]) / 2;  // ids are the order of addition here
        REQUIRE(touching[q]);
        const auto& got = saved_states[s];
        const auto& want = history_ref[q];
        INFO("pair " << q);
        const double spring = std::hypot(want[0], want[1], want[2]),
                     roll = std::hypot(want[3], want[4], want[5]);
        for (int e = 0; e < 3; ++e) CHECK(std::abs(got[e] - want[e]) <= 1e-12 * spring + 1e-300);
        for (int e = 3; e < 6; ++e) CHECK(std::abs(got[e] - want[e]) <= 1e-12 * roll + 1e-300);
        CHECK(std::abs(got[6] - want[6]) <= 1e-12 * std::abs(want[6]) + 1e-300);
        CHECK(std::abs(got[7] - want[7]) <= 1e-12 * std::abs(want[7]) + 1e-300);
      }
    }
  }
}
