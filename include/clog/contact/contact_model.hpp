#pragma once
/// @file
/// One adhesive contact, evaluated from its geometry, its kinematics and its history: the normal
/// force of the chosen model (JKR, Hertz or DMT), normal damping, and the spring-dashpot-sliders
/// of sliding, twisting and rolling (the paper's Eqs. 6–8; Marshall 2009, J. Comput. Phys. 228,
/// 1541, Sec. 3). The laws are chosen per slot in ContactLaws (contact_laws.hpp).

#include <string_view>
#include <type_traits>

#include "clog/contact/contact_laws.hpp"
#include "clog/contact/material.hpp"
#include "clog/core/vec3.hpp"

namespace clog::contact {

/// What a contact remembers between steps (stored per contact, keyed by the pair's ids).
struct ContactState {
  Vec3 sliding = Vec3::Zero();  ///< ξ_S, sliding spring displacement in the tangent plane, m
  Vec3 rolling = Vec3::Zero();  ///< ξ_R, rolling displacement in the tangent plane, m
  double twisting = 0.0;        ///< φ_T, twist angle of the spring, rad
  double contact_radius_root = 0.0;  ///< s = â^{1/2} of the last evaluation (0: new contact)
};

/// Constants of one pair of bodies, computed once from PairProperties (per pair of radii).
struct ContactConstants {
  double radius, mass, modulus, shear_modulus;  ///< R, m*, E*, G*
  double pull_off_force;      ///< F_C: 3πγR (JKR), 4πγR (DMT), 0 (Hertz, or γ = 0), N
  double a0;                  ///< a_0, m (JKR only, else 0)
  double critical_overlap;    ///< δ_C, m (JKR only, else 0: the contact ends at δ < 0)
  double alpha;               ///< α(e)
  double damping_scale;       ///< α √(2 m* (4/3) E* a_0): η_N = damping_scale · â^{1/2} (JKR)
  double friction;            ///< τ_f
  double rolling_limit;       ///< θ_crit R, m: largest rolling displacement
};

/// The constants of a pair under `laws` (assumed valid: ContactLaws::validate).
ContactConstants contact_constants(const PairProperties& pair, const ContactLaws& laws);

/// Geometry and motion of the two bodies at a contact. Body j may be a wall (zero velocity).
struct ContactKinematics {
  Vec3 normal;             ///< n, unit vector from body j to body i
  double overlap;          ///< δ = r_i + r_j − |x_i − x_j| (negative: a gap), m
  Vec3 relative_velocity;  ///< v_i − v_j of the centres, m/s
  Vec3 omega_i, omega_j;   ///< angular velocities, rad/s
  double lever_i, lever_j; ///< distances from the centres to the contact point (r_i, r_j), m
};

/// Force on body i (body j receives −force) and the torques on both.
struct ContactResult {
  Vec3 force = Vec3::Zero();
  Vec3 torque_i = Vec3::Zero();
  Vec3 torque_j = Vec3::Zero();
  double elastic_normal_force = 0.0;  ///< F_ne, N (> 0 repulsive)
  double contact_radius = 0.0;        ///< a, m
};

/// Whether a contact exists: it forms at touch (δ >= 0) and, if it existed, persists while
/// δ > −δ_C (JKR hysteresis). For Hertz and DMT (and JKR with γ = 0) δ_C = 0: it ends at δ < 0.
inline bool in_contact(double overlap, bool was_in_contact, const ContactConstants& c) {
  return overlap >= 0.0 || (was_in_contact && overlap > -c.critical_overlap);
}
/// in_contact from the squared distance of the centres, `distance2`, of two bodies whose radii add
/// up to `touch`, without its square root: δ >= 0 is d² <= touch², δ > −δ_C is d² < (touch + δ_C)².
inline bool in_contact_at(double distance2, double touch, bool was_in_contact, const ContactConstants& c) {
  const double reach = touch + c.critical_overlap;
  return distance2 <= touch * touch || (was_in_contact && distance2 < reach * reach);
}

/// Evaluates the contact over a step dt with normal model N, updating its history (springs
/// integrated over dt, kept in the tangent plane as the contact rotates, truncated at the
/// Coulomb-type limits of Eq. 8 when they slip). Order (as LAMMPS granular): normal force,
/// damping, critical force, sliding, twisting, rolling. Call only when in_contact() holds. The
/// pair loop calls this with N fixed outside the loop (with_normal_model); `laws.normal` is not
/// read.
template <NormalModel N>
ContactResult evaluate_contact(const ContactConstants& c, const ContactLaws& laws,
                               const ContactKinematics& k, ContactState& state, double dt);
extern template ContactResult evaluate_contact<NormalModel::hertz>(const ContactConstants&, const ContactLaws&,
                                                                   const ContactKinematics&, ContactState&, double);
extern template ContactResult evaluate_contact<NormalModel::jkr>(const ContactConstants&, const ContactLaws&,
                                                                 const ContactKinematics&, ContactState&, double);
extern template ContactResult evaluate_contact<NormalModel::dmt>(const ContactConstants&, const ContactLaws&,
                                                                 const ContactKinematics&, ContactState&, double);

/// Calls f(std::integral_constant<NormalModel, model>{}) and returns its result: the one switch
/// on the normal model, made outside a loop that then calls evaluate_contact<decltype(tag)::value>.
template <class F>
decltype(auto) with_normal_model(NormalModel model, F&& f) {
  switch (model) {
    case NormalModel::hertz: return f(std::integral_constant<NormalModel, NormalModel::hertz>{});
    case NormalModel::dmt: return f(std::integral_constant<NormalModel, NormalModel::dmt>{});
    case NormalModel::jkr: break;
  }
  return f(std::integral_constant<NormalModel, NormalModel::jkr>{});
}

/// evaluate_contact with the normal model of `laws` (one switch per call: for single contacts).
ContactResult evaluate_contact(const ContactConstants& c, const ContactLaws& laws,
                               const ContactKinematics& k, ContactState& state, double dt);

}  // namespace clog::contact
