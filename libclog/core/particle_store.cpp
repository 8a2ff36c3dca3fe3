#include "clog/core/particle_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "clog/core/error.hpp"
#include "clog/core/serialization.hpp"
#include "clog/core/units.hpp"

namespace clog {

namespace {

void require_finite_vector(const char* parameter, const Vec3& v) {
  for (int a = 0; a < 3; ++a) require_finite("ParticleStore::add", parameter, v[a]);
}

}  // namespace

// Applies f to every per-particle array that is allocated, so that add/remove/permute/save stay
// in step with the list of fields. Self is ParticleStore or const ParticleStore.
template <class Self, class F>
void ParticleStore::for_each_array(Self& self, F&& f) {
  f(self.position_); f(self.velocity_); f(self.angular_velocity_); f(self.force_);
  f(self.radius_); f(self.mass_); f(self.inertia_); f(self.id_); f(self.flags_);
  if (self.has(OptionalField::torque)) f(self.torque_);
  if (self.has(OptionalField::charge)) f(self.charge_);
  if (self.has(OptionalField::orientation)) f(self.orientation_);
  if (self.has(OptionalField::multi_rate)) {
    f(self.collision_force_);
    f(self.collision_torque_);
    f(self.rest_state_);
  }
}

std::uint64_t ParticleStore::add(const NewParticle& p) {
  require_positive("ParticleStore::add", "radius", p.radius);
  require_positive("ParticleStore::add", "density", p.density);
  require_finite_vector("position", p.position);
  require_finite_vector("velocity", p.velocity);
  require_finite_vector("angular_velocity", p.angular_velocity);
  require_finite("ParticleStore::add", "charge", p.charge);

  // A charged particle needs the charge field: allocate it rather than drop the charge.
  if (p.charge != 0.0 && !has(OptionalField::charge)) enable(OptionalField::charge);
  const double mass = 4.0 / 3.0 * units::pi * p.radius * p.radius * p.radius * p.density;
  position_.push_back(p.position);
  velocity_.push_back(p.velocity);
  angular_velocity_.push_back(p.angular_velocity);
  force_.push_back(Vec3::Zero());
  radius_.push_back(p.radius);
  mass_.push_back(mass);
  inertia_.push_back(0.4 * mass * p.radius * p.radius);
  id_.push_back(next_id_);
  flags_.push_back(flag_free);
  if (has(OptionalField::torque)) torque_.push_back(Vec3::Zero());
  if (has(OptionalField::charge)) charge_.push_back(p.charge);
  if (has(OptionalField::orientation)) orientation_.push_back(Eigen::Quaterniond::Identity());
  if (has(OptionalField::multi_rate)) {
    collision_force_.push_back(Vec3::Zero());
    collision_torque_.push_back(Vec3::Zero());
    rest_state_.push_back(RestState{});
  }
  ++layout_version_;
  return next_id_++;
}

void ParticleStore::remove(std::size_t i) {
  const std::size_t last = size() - 1;
  for_each_array(*this, [&](auto& a) {
    a[i] = a[last];
    a.pop_back();
  });
  ++layout_version_;
}

std::size_t ParticleStore::remove_flagged(std::uint8_t flag) {
  const std::size_t n = size();
  kept_.clear();  // reused buffer: no allocation once it has grown
  for (std::size_t i = 0; i < n; ++i)
    if ((flags_[i] & flag) == 0) kept_.push_back(static_cast<std::uint32_t>(i));
  if (kept_.size() == n) return 0;
  for_each_array(*this, [&](auto& a) {
    for (std::size_t k = 0; k < kept_.size(); ++k) a[k] = a[kept_[k]];
    a.resize(kept_.size());
  });
  ++layout_version_;
  return n - kept_.size();
}

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  if (order.size() != size())
    throw_out_of_range("ParticleStore::permute", "order.size()", double(order.size()),
                       "the number of particles");
  for_each_array(*this, [&](auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    // Every field type is a plain array of numbers, so a byte buffer reused across calls holds
    // the copy: re-sorting allocates nothing once the buffer has grown.
    static_assert(alignof(T) <= alignof(ScratchBlock));
    if (a.empty()) return;  // an unallocated optional field (and memcpy may not take null)
    const std::size_t bytes = a.size() * sizeof(T);
    scratch_.resize((bytes + sizeof(ScratchBlock) - 1) / sizeof(ScratchBlock));
    std::memcpy(static_cast<void*>(scratch_.data()), static_cast<const void*>(a.data()), bytes);
    const auto* copy = reinterpret_cast<const T*>(scratch_.data());
    for (std::size_t k = 0; k < order.size(); ++k) a[k] = copy[order[k]];
  });
  ++layout_version_;
}

void ParticleStore::enable(FieldSet fields) {
  const std::size_t n = size();
  if (fields.contains(OptionalField::torque) && !has(OptionalField::torque))
    torque_.assign(n, Vec3::Zero());
  if (fields.contains(OptionalField::charge) && !has(OptionalField::charge)) charge_.assign(n, 0.0);
  if (fields.contains(OptionalField::orientation) && !has(OptionalField::orientation))
    orientation_.assign(n, Eigen::Quaterniond::Identity());
  if (fields.contains(OptionalField::multi_rate) && !has(OptionalField::multi_rate)) {
    collision_force_.assign(n, Vec3::Zero());
    collision_torque_.assign(n, Vec3::Zero());
    rest_state_.assign(n, RestState{});
  }
  enabled_ = enabled_ | fields;
}

double ParticleStore::max_radius() const {
  return radius_.empty() ? 0.0 : *std::max_element(radius_.begin(), radius_.end());
}

void ParticleStore::save(BinaryWriter& out) const {
  out.write_tag("particles");
  out.write(enabled_.bits());
  out.write(next_id_);
  for_each_array(*this, [&](const auto& a) { out.write_array(std::span(a)); });
}

void ParticleStore::load(BinaryReader& in) {
  in.expect_tag("particles");
  const auto bits = in.read<std::uint8_t>();
  enabled_ = FieldSet();
  for (auto f : {OptionalField::charge, OptionalField::torque, OptionalField::orientation, OptionalField::multi_rate})
    if (bits & static_cast<std::uint8_t>(f)) enabled_ = enabled_ | f;
  next_id_ = in.read<std::uint64_t>();
  for_each_array(*this, [&](auto& a) { in.read_array(a); });
  const std::size_t n = id_.size();
  bool consistent = true;
  for_each_array(*this, [&](auto& a) { consistent = consistent && a.size() == n; });
  if (!consistent) throw Error("ParticleStore::load: arrays of different lengths in the state");
  ++layout_version_;
}

}  // namespace clog
