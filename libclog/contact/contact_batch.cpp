#include "contact_batch.hpp"

#include "contact_kernel.hpp"

namespace clog::contact {

namespace {

using Column = std::array<double, ContactBatch::width>;  // one double per lane

Lanes load(const Column& a) {
  return Lanes(a.data(), stdx::vector_aligned);
}
LaneVec<Lanes> load(const std::array<Column, 3>& a) {
  return {load(a[0]), load(a[1]), load(a[2])};
}
void store(const Lanes& v, Column& a) {
  v.copy_to(a.data(), stdx::vector_aligned);
}
void store(const LaneVec<Lanes>& v, std::array<Column, 3>& a) {
  store(v.x, a[0]);
  store(v.y, a[1]);
  store(v.z, a[2]);
}

}  // namespace

template <NormalModel N>
void ContactBatch::evaluate(const ContactLaws& laws, const BatchInputs& in, double dt,
                            bool advance) {
  // Lanes past size_ repeat the first pair: they compute what it does and are not delivered.
  for (std::size_t lane = size_; lane < width; ++lane) {
    pairs_[lane] = pairs_[0];
    for (auto& axis : displacement_) axis[lane] = axis[0];
    touch_[lane] = touch_[0];
  }
  // One double, or one Vec3, of each lane's pair, read through `of(pair)`.
  const auto gather = [&](auto&& of) { return Lanes([&](auto lane) { return of(pairs_[lane]); }); };
  const auto gather_vector = [&](auto&& of) {
    return LaneVec<Lanes>{gather([&](const Pair& p) { return of(p)[0]; }),
                          gather([&](const Pair& p) { return of(p)[1]; }),
                          gather([&](const Pair& p) { return of(p)[2]; })};
  };
  const auto constant = [&](double ContactConstants::*field) {
    return gather([&](const Pair& p) { return in.constants[p.k].*field; });
  };
  using C = ContactConstants;
  const LaneConstants<Lanes> c{
      constant(&C::radius),           constant(&C::mass),           constant(&C::modulus),
      constant(&C::shear_modulus),    constant(&C::pull_off_force), constant(&C::a0),
      constant(&C::critical_overlap), constant(&C::alpha),          constant(&C::damping_scale),
      constant(&C::friction),         constant(&C::rolling_limit)};
  const LaneVec<Lanes> d = load(displacement_);
  const Lanes distance = sqrt(squared_norm(d));
  const LaneKinematics<Lanes> k{
      d / distance,
      load(touch_) - distance,
      gather_vector([&](const Pair& p) { return in.velocity[p.i] - in.velocity[p.j]; }),
      gather_vector([&](const Pair& p) -> const Vec3& { return in.angular_velocity[p.i]; }),
      gather_vector([&](const Pair& p) -> const Vec3& { return in.angular_velocity[p.j]; }),
      gather([&](const Pair& p) { return in.radius[p.i]; }),
      gather([&](const Pair& p) { return in.radius[p.j]; })};
  LaneState<Lanes> state{
      gather_vector([&](const Pair& p) -> const Vec3& { return in.history[p.k].sliding; }),
      gather_vector([&](const Pair& p) -> const Vec3& { return in.history[p.k].rolling; }),
      gather([&](const Pair& p) { return in.history[p.k].twisting; }),
      gather([&](const Pair& p) { return in.history[p.k].contact_radius_root; })};

  const LaneResult<Lanes> r = evaluate_lanes<N>(c, laws, k, state, dt);
  store(r.force, force_);
  store(r.torque_i, torque_i_);
  store(r.torque_j, torque_j_);
  if (!advance) return;
  std::array<Column, 3> sliding, rolling;
  Column twisting, root;
  store(state.sliding, sliding);
  store(state.rolling, rolling);
  store(state.twisting, twisting);
  store(state.root, root);
  for (std::size_t lane = 0; lane < size_; ++lane)
    in.history[pairs_[lane].k] = {Vec3(sliding[0][lane], sliding[1][lane], sliding[2][lane]),
                                  Vec3(rolling[0][lane], rolling[1][lane], rolling[2][lane]),
                                  twisting[lane], root[lane]};
}

template void ContactBatch::evaluate<NormalModel::hertz>(const ContactLaws&, const BatchInputs&,
                                                         double, bool);
template void ContactBatch::evaluate<NormalModel::jkr>(const ContactLaws&, const BatchInputs&,
                                                       double, bool);
template void ContactBatch::evaluate<NormalModel::dmt>(const ContactLaws&, const BatchInputs&,
                                                       double, bool);

}  // namespace clog::contact
