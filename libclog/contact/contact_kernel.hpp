#pragma once
/// @file
/// The contact model (contact_model.hpp) written once for a value type V: `double` evaluates one
/// contact (evaluate_contact), `Lanes` several side by side (ContactBatch, the pair loop). The
/// scalar code's branches are masks and selects here (lanes.hpp), each lane computing exactly
/// what evaluate_contact computes for it; work that no lane of a group needs (a slip, a turned
/// normal, a broken cap) is skipped with `any`. Private to the contact module.

#include "clog/contact/contact_laws.hpp"
#include "clog/contact/contact_model.hpp"
#include "clog/contact/damping.hpp"
#include "clog/contact/dmt.hpp"
#include "clog/contact/jkr.hpp"
#include "lanes.hpp"

namespace clog::contact {

/// s_b = 6^{−1/3}: where f(s) = s⁴ − (2/3)s − c/2 has f' = 0 (the break point, jkr.hpp).
inline constexpr double jkr_root_break = 1.0 / cbrt6;

/// s = â^{1/2} on the stable JKR branch for δ/δ_C = `ratio` (jkr.hpp, contact_radius_root), lane by
/// lane. A lane whose `guess` exceeds 1.05 s_b starts there (a guess left of the root first
/// overshoots to its right: f is convex); any other lane starts at max(1, (1.5 c)^{1/4}), right of
/// the root. Then Newton decreases monotonically onto the root, and a lane stops once f <= 0 (on
/// the root to round-off) or its step is below 1e-9 s (quadratic convergence: the error left is
/// ~1e-18 s); at most 80 iterations (linear convergence next to the double root at δ = −δ_C).
template <class V>
CLOG_LANES_INLINE V jkr_root(V ratio, V guess) {
  using std::max, std::sqrt;
  const V c = max(ratio, V(-1.0)) / cbrt6;
  const auto f = [&](const V& s) { return s * s * s * s - (2.0 / 3.0) * s - 0.5 * c; };
  const auto slope = [](const V& s) { return 4.0 * s * s * s - 2.0 / 3.0; };
  const V cold = max(V(1.0), sqrt(sqrt(max(1.5 * c, V(0.0)))));
  const V f_guess = f(guess);
  const V warm = choose(f_guess < 0.0, guess - f_guess / slope(guess), guess);
  V s = choose(guess > 1.05 * jkr_root_break, warm, cold);
  Mask<V> running = ratio == ratio;  // a NaN ratio stops at once (and is returned below)
  for (int iteration = 0; iteration < 80; ++iteration) {
    const V fs = f(s);
    running = running && fs > 0.0;
    if (!any(running)) break;
    const V step = fs / slope(s);
    s = choose(running, s - step, s);
    running = running && !(step <= 1e-9 * s);
  }
  return choose(ratio == ratio, s, ratio);
}

/// A ContactConstants per lane.
template <class V>
struct LaneConstants {
  V radius, mass, modulus, shear_modulus, pull_off_force, a0, critical_overlap, alpha,
      damping_scale, friction, rolling_limit;
};
/// A ContactKinematics per lane.
template <class V>
struct LaneKinematics {
  LaneVec<V> normal;
  V overlap;
  LaneVec<V> relative_velocity, omega_i, omega_j;
  V lever_i, lever_j;
};
/// A ContactState per lane.
template <class V>
struct LaneState {
  LaneVec<V> sliding, rolling;
  V twisting, root;
};
/// A ContactResult per lane.
template <class V>
struct LaneResult {
  LaneVec<V> force, torque_i, torque_j;
  V elastic_normal_force, contact_radius;
};

/// Keeps a spring displacement in the tangent plane of the (rotated) contact with its length:
/// the rotate step of the spring-dashpot-slider (Luding 2008, Eq. 17; LAMMPS granular). When the
/// normal has hardly turned (along² <= 1e-12 |spring|²) the projection alone is kept (the length
/// changes by < 1e-12).
template <class V>
CLOG_LANES_INLINE LaneVec<V> rotate_into_plane(const LaneVec<V>& spring, const LaneVec<V>& n) {
  using std::sqrt;
  const V along = dot(spring, n);
  const LaneVec<V> in_plane = spring - along * n;
  const V length2 = squared_norm(spring);
  const Mask<V> turned = along * along > 1e-12 * length2;
  if (!any(turned)) return in_plane;
  const V in_plane2 = squared_norm(in_plane);
  const LaneVec<V> kept =
      choose(in_plane2 > 0.0, V(sqrt(length2 / in_plane2)) * in_plane, LaneVec<V>::zero());
  return choose(turned, kept, in_plane);
}

/// The contact model over dt with normal model N (contact_model.hpp, evaluate_contact: the
/// paper's Eqs. 6–8), for each lane; updates the lanes' history.
template <NormalModel N, class V>
CLOG_LANES_INLINE LaneResult<V> evaluate_lanes(const LaneConstants<V>& c, const ContactLaws& laws,
                                               const LaneKinematics<V>& k, LaneState<V>& state,
                                               double dt) {
  using std::abs, std::copysign, std::max, std::sqrt;
  LaneResult<V> out;
  const LaneVec<V>& n = k.normal;

  // --- normal: JKR (Eq. 6; Hertz when γ = 0), Hertz or DMT, with the contact radius a ---
  // JKR: s = â^{1/2} serves F_ne = 4 F_C â (â² − s), η_N = damping_scale·s and the rolling
  // stiffness 4 F_C â s: one square root instead of three.
  V a(0.0), F_ne(0.0), a_hat(1.0), root(1.0), eta_N(0.0);
  Mask<V> neck = c.pull_off_force > 0.0;
  if constexpr (N != NormalModel::jkr) neck = Mask<V>(false);
  if (any(neck)) {
    root = jkr_root(k.overlap / c.critical_overlap, state.root);
    state.root = choose(neck, root, state.root);
    a_hat = root * root;
    a = a_hat * c.a0;
    F_ne = 4.0 * c.pull_off_force * a_hat * (a_hat * a_hat - root);
    eta_N = c.damping_scale * root;
  }
  if (!all(neck)) {  // Hertz (Johnson 1985, Ch. 4) or DMT (dmt.hpp): Hertz's a and k_N
    const V a_hertz = sqrt(c.radius * max(k.overlap, V(0.0)));  // hertz_contact_radius
    const V F_hertz = N == NormalModel::dmt
                          ? V(dmt_normal_force(a_hertz, c.radius, c.modulus, c.pull_off_force))
                          : V(hertz_normal_force(a_hertz, c.radius, c.modulus));
    const V eta_hertz =
        choose(c.alpha > 0.0,
               V(normal_damping_coefficient(c.alpha, c.mass, normal_stiffness(a_hertz, c.modulus))),
               V(0.0));
    a = choose(neck, a, a_hertz);
    F_ne = choose(neck, F_ne, F_hertz);
    eta_N = choose(neck, eta_N, eta_hertz);
    a_hat = choose(neck, a_hat, V(1.0));
    root = choose(neck, root, V(1.0));
  }
  out.elastic_normal_force = F_ne;
  out.contact_radius = a;

  // --- damping: F_nd = −η_N v_n, η_N = α √(2 m* k_N) (Eq. 6; see damping.hpp for the 2) ---
  const V v_n = dot(k.relative_velocity, n);
  out.force = (F_ne - eta_N * v_n) * n;
  out.torque_i = out.torque_j = LaneVec<V>::zero();

  // --- critical force of the sliders (Eq. 8): F_S,crit = τ_f |F_ne + 2 F_C| ---
  const V F_S_crit = c.friction * abs(F_ne + 2.0 * c.pull_off_force);
  // Tangential stiffness k_T = 8 G* a and dashpot η_T = η_N (Marshall 2009, Eqs. 18–19).
  const V k_T = 8.0 * c.shear_modulus * a;
  const V eta_T = eta_N;

  // --- sliding (Eq. 7, first line) ---
  if (laws.tangential == TangentialModel::mindlin) {
    // Velocity of i's surface relative to j's at the contact point, tangential part.
    const LaneVec<V> v_c =
        k.relative_velocity - cross(k.lever_i * k.omega_i + k.lever_j * k.omega_j, n);
    const LaneVec<V> v_s = v_c - dot(v_c, n) * n;
    state.sliding = rotate_into_plane(state.sliding, n) + v_s * V(dt);  // rotate, then increment
    LaneVec<V> F_S = -(k_T * state.sliding) - eta_T * v_s;              // trial force
    const V magnitude2 = squared_norm(F_S);
    const Mask<V> slip = magnitude2 > F_S_crit * F_S_crit;
    if (any(slip)) {  // slip: force at the limit, spring rewritten to match
      const LaneVec<V> F_limit = V(F_S_crit / sqrt(magnitude2)) * F_S;
      const LaneVec<V> spring =
          choose(k_T > 0.0, -(F_limit + eta_T * v_s) / k_T, LaneVec<V>::zero());
      F_S = choose(slip, F_limit, F_S);
      state.sliding = choose(slip, spring, state.sliding);
    }
    out.force += F_S;
    // The force acts at the contact point, −r_i n from i and +r_j n from j.
    out.torque_i += cross(-(k.lever_i * n), F_S);
    out.torque_j += cross(-(k.lever_j * n), F_S);  // = (r_j n) × (−F_S)
  }

  // --- twisting (Eq. 7, second line): k_Q = k_T a²/2, η_Q = η_T a²/2, limit 3π a F_S,crit/16 ---
  if (laws.twisting == TwistingModel::marshall) {
    const V Omega_T = dot(k.omega_i - k.omega_j, n);
    state.twisting += Omega_T * dt;
    const V k_Q = 0.5 * k_T * a * a, eta_Q = 0.5 * eta_T * a * a;
    V M_T = -k_Q * state.twisting - eta_Q * Omega_T;
    const V M_T_crit = 3.0 * pi * a * F_S_crit / 16.0;
    const Mask<V> slip = abs(M_T) > M_T_crit;
    if (any(slip)) {
      const V M_limit = copysign(M_T_crit, M_T);
      state.twisting = choose(
          slip, choose(k_Q > 0.0, V(-(M_limit + eta_Q * Omega_T) / k_Q), V(0.0)), state.twisting);
      M_T = choose(slip, M_limit, M_T);
    }
    out.torque_i += M_T * n;
    out.torque_j -= M_T * n;
  }

  // --- rolling (Eq. 7, third line): M_R = 4 F_C â^{3/2} (n × ξ_R), |ξ_R| <= θ_crit R (Eq. 8) ---
  // JKR only (contact_laws.hpp); with γ = 0 there is no neck and no rolling torque.
  if (N == NormalModel::jkr && laws.rolling == RollingModel::marshall && any(neck)) {
    // Rolling velocity v_L = −R (Ω_i − Ω_j) × n (Marshall 2009 Eq. 24, equal-curvature form).
    const LaneVec<V> v_L = -(c.radius * cross(k.omega_i - k.omega_j, n));
    const LaneVec<V> rolling = rotate_into_plane(state.rolling, n) + v_L * V(dt);
    const V length2 = squared_norm(rolling);
    const Mask<V> limited = length2 > c.rolling_limit * c.rolling_limit;
    // rolls irreversibly where limited: the spring at its limit
    const LaneVec<V> capped =
        any(limited) ? choose(limited, V(c.rolling_limit / sqrt(length2)) * rolling, rolling)
                     : rolling;
    state.rolling = choose(neck, capped, state.rolling);
    const LaneVec<V> M_R =
        choose(neck, V(4.0 * c.pull_off_force * a_hat * root) * cross(n, state.rolling),
               LaneVec<V>::zero());
    out.torque_i += M_R;
    out.torque_j -= M_R;
  }
  return out;
}

}  // namespace clog::contact
