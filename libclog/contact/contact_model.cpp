#include "clog/contact/contact_model.hpp"

#include <cmath>

#include "clog/contact/damping.hpp"
#include "clog/contact/dmt.hpp"
#include "clog/contact/jkr.hpp"

namespace clog::contact {

ContactConstants contact_constants(const PairProperties& p, const ContactLaws& laws) {
  ContactConstants c{};
  c.radius = p.radius;
  c.mass = p.mass;
  c.modulus = p.elastic_modulus;
  c.shear_modulus = p.shear_modulus;
  // JKR has a neck (a_0, δ_C); DMT only its pull-off force; Hertz neither.
  const bool jkr = laws.normal == NormalModel::jkr && p.surface_energy > 0.0;
  const bool dmt = laws.normal == NormalModel::dmt && p.surface_energy > 0.0;
  c.pull_off_force = jkr   ? pull_off_force(p.surface_energy, p.radius)
                     : dmt ? dmt_pull_off_force(p.surface_energy, p.radius)
                           : 0.0;
  c.a0 = jkr ? equilibrium_contact_radius(p.surface_energy, p.radius, p.elastic_modulus) : 0.0;
  c.critical_overlap = jkr ? critical_overlap(c.a0, p.radius) : 0.0;
  c.alpha = laws.damping == DampingModel::restitution ? damping_ratio_from_restitution(p.restitution) : 0.0;
  c.damping_scale = normal_damping_coefficient(c.alpha, c.mass, normal_stiffness(c.a0, c.modulus));
  c.friction = p.friction;
  c.rolling_limit = p.rolling_angle * p.radius;
  return c;
}

namespace {

// Keeps a spring displacement in the tangent plane of the (rotated) contact with its length:
// the rotate step of the spring-dashpot-slider (Luding 2008, Eq. 17; LAMMPS granular). When the
// normal has hardly turned the projection alone is kept (the length changes by < 1e-12).
Vec3 rotate_into_plane(const Vec3& spring, const Vec3& n) {
  const double along = spring.dot(n);
  const Vec3 in_plane = spring - along * n;
  const double length2 = spring.squaredNorm();
  if (along * along <= 1e-12 * length2) return in_plane;
  const double in_plane2 = in_plane.squaredNorm();
  return in_plane2 > 0.0 ? Vec3(in_plane * std::sqrt(length2 / in_plane2)) : Vec3::Zero();
}

}  // namespace

template <NormalModel N>
ContactResult evaluate_contact(const ContactConstants& c, const ContactLaws& laws,
                               const ContactKinematics& k, ContactState& state, double dt) {
  ContactResult out;
  const Vec3& n = k.normal;

  // --- normal: JKR (Eq. 6; Hertz when γ = 0), Hertz or DMT, with the contact radius a ---
  // JKR: s = â^{1/2} serves F_ne = 4 F_C â (â² − s), η_N = damping_scale·s and the rolling
  // stiffness 4 F_C â s: one square root instead of three.
  double a, F_ne, a_hat = 1.0, root = 1.0, eta_N;
  if (N == NormalModel::jkr && c.pull_off_force > 0.0) {
    root = contact_radius_root(k.overlap / c.critical_overlap, state.contact_radius_root);
    state.contact_radius_root = root;
    a_hat = root * root;
    a = a_hat * c.a0;
    F_ne = 4.0 * c.pull_off_force * a_hat * (a_hat * a_hat - root);
    eta_N = c.damping_scale * root;
  } else {  // Hertz (Johnson 1985, Ch. 4) or DMT (dmt.hpp): Hertz's a and k_N
    a = hertz_contact_radius(k.overlap, c.radius);
    F_ne = N == NormalModel::dmt ? dmt_normal_force(a, c.radius, c.modulus, c.pull_off_force)
                                 : hertz_normal_force(a, c.radius, c.modulus);
    eta_N = c.alpha > 0.0 ? normal_damping_coefficient(c.alpha, c.mass, normal_stiffness(a, c.modulus)) : 0.0;
  }
  out.elastic_normal_force = F_ne;
  out.contact_radius = a;

  // --- damping: F_nd = −η_N v_n, η_N = α √(2 m* k_N) (Eq. 6; see damping.hpp for the 2) ---
  const double v_n = k.relative_velocity.dot(n);
  out.force = (F_ne - eta_N * v_n) * n;

  // --- critical force of the sliders (Eq. 8): F_S,crit = τ_f |F_ne + 2 F_C| ---
  const double F_S_crit = c.friction * std::abs(F_ne + 2.0 * c.pull_off_force);
  // Tangential stiffness k_T = 8 G* a and dashpot η_T = η_N (Marshall 2009, Eqs. 18–19).
  const double k_T = 8.0 * c.shear_modulus * a;
  const double eta_T = eta_N;

  // --- sliding (Eq. 7, first line) ---
  if (laws.tangential == TangentialModel::mindlin) {
    // Velocity of i's surface relative to j's at the contact point, tangential part.
    const Vec3 v_c = k.relative_velocity - (k.lever_i * k.omega_i + k.lever_j * k.omega_j).cross(n);
    const Vec3 v_s = v_c - v_c.dot(n) * n;
    state.sliding = rotate_into_plane(state.sliding, n) + v_s * dt;  // rotate, then increment
    Vec3 F_S = -k_T * state.sliding - eta_T * v_s;                   // trial force
    const double magnitude2 = F_S.squaredNorm();
    if (magnitude2 > F_S_crit * F_S_crit) {  // slip: force at the limit, spring rewritten to match
      F_S *= F_S_crit / std::sqrt(magnitude2);
      state.sliding = k_T > 0.0 ? Vec3(-(F_S + eta_T * v_s) / k_T) : Vec3::Zero();
    }
    out.force += F_S;
    // The force acts at the contact point, −r_i n from i and +r_j n from j.
    out.torque_i += (-k.lever_i * n).cross(F_S);
    out.torque_j += (-k.lever_j * n).cross(F_S);  // = (r_j n) × (−F_S)
  }

  // --- twisting (Eq. 7, second line): k_Q = k_T a²/2, η_Q = η_T a²/2, limit 3π a F_S,crit/16 ---
  if (laws.twisting == TwistingModel::marshall) {
    const double Omega_T = (k.omega_i - k.omega_j).dot(n);
    state.twisting += Omega_T * dt;
    const double k_Q = 0.5 * k_T * a * a, eta_Q = 0.5 * eta_T * a * a;
    double M_T = -k_Q * state.twisting - eta_Q * Omega_T;
    const double M_T_crit = 3.0 * pi * a * F_S_crit / 16.0;
    if (std::abs(M_T) > M_T_crit) {
      M_T = std::copysign(M_T_crit, M_T);
      state.twisting = k_Q > 0.0 ? -(M_T + eta_Q * Omega_T) / k_Q : 0.0;
    }
    out.torque_i += M_T * n;
    out.torque_j -= M_T * n;
  }

  // --- rolling (Eq. 7, third line): M_R = 4 F_C â^{3/2} (n × ξ_R), |ξ_R| <= θ_crit R (Eq. 8) ---
  // JKR only (contact_laws.hpp); with γ = 0 there is no neck and no rolling torque.
  if (N == NormalModel::jkr && laws.rolling == RollingModel::marshall && c.pull_off_force > 0.0) {
    // Rolling velocity v_L = −R (Ω_i − Ω_j) × n (Marshall 2009 Eq. 24, equal-curvature form).
    const Vec3 v_L = -c.radius * (k.omega_i - k.omega_j).cross(n);
    state.rolling = rotate_into_plane(state.rolling, n) + v_L * dt;
    const double length2 = state.rolling.squaredNorm();
    if (length2 > c.rolling_limit * c.rolling_limit)  // rolls irreversibly: spring at its limit
      state.rolling *= c.rolling_limit / std::sqrt(length2);
    const Vec3 M_R = 4.0 * c.pull_off_force * a_hat * root * n.cross(state.rolling);
    out.torque_i += M_R;
    out.torque_j -= M_R;
  }
  return out;
}

template ContactResult evaluate_contact<NormalModel::hertz>(const ContactConstants&, const ContactLaws&,
                                                            const ContactKinematics&, ContactState&, double);
template ContactResult evaluate_contact<NormalModel::jkr>(const ContactConstants&, const ContactLaws&,
                                                          const ContactKinematics&, ContactState&, double);
template ContactResult evaluate_contact<NormalModel::dmt>(const ContactConstants&, const ContactLaws&,
                                                          const ContactKinematics&, ContactState&, double);

ContactResult evaluate_contact(const ContactConstants& c, const ContactLaws& laws, const ContactKinematics& k,
                               ContactState& state, double dt) {
  return with_normal_model(laws.normal, [&](auto model) {
    return evaluate_contact<decltype(model)::value>(c, laws, k, state, dt);
  });
}

}  // namespace clog::contact
