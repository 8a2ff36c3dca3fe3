#include "clog/contact/contact_model.hpp"

#include <cmath>

#include "clog/contact/damping.hpp"
#include "clog/contact/dmt.hpp"
#include "clog/contact/jkr.hpp"
#include "contact_kernel.hpp"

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

LaneVec<double> lanes(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vec(const LaneVec<double>& v) { return {v.x, v.y, v.z}; }

}  // namespace

// One contact: the kernel (contact_kernel.hpp) with one lane.
template <NormalModel N>
ContactResult evaluate_contact(const ContactConstants& c, const ContactLaws& laws,
                               const ContactKinematics& k, ContactState& state, double dt) {
  const LaneConstants<double> constants{c.radius,         c.mass, c.modulus, c.shear_modulus, c.pull_off_force,
                                        c.a0,             c.critical_overlap,  c.alpha,        c.damping_scale,
                                        c.friction,       c.rolling_limit};
  const LaneKinematics<double> kinematics{lanes(k.normal), k.overlap,  lanes(k.relative_velocity),
                                          lanes(k.omega_i), lanes(k.omega_j), k.lever_i, k.lever_j};
  LaneState<double> history{lanes(state.sliding), lanes(state.rolling), state.twisting, state.contact_radius_root};
  const LaneResult<double> r = evaluate_lanes<N>(constants, laws, kinematics, history, dt);
  state = {vec(history.sliding), vec(history.rolling), history.twisting, history.root};
  return {vec(r.force), vec(r.torque_i), vec(r.torque_j), r.elastic_normal_force, r.contact_radius};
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
