#pragma once
// Test helpers: small effects with closed-form behaviour (repulsion, trap, constant force and
// torque), used to exercise the engine.

#include <clog/core.hpp>

namespace clog::testing {

/// Linear (Hookean) repulsion between overlapping spheres, F = k·overlap along the centre line;
/// a stand-in for a real contact law so that the engine's pair machinery is exercised.
class LinearRepulsion final : public Effect {
 public:
  explicit LinearRepulsion(double stiffness) : k_(stiffness) {}
  std::string name() const override { return "linear repulsion"; }
  bool needs_neighbors() const override { return true; }
  void add_forces(const StepContext& c, const ParticleStore& p, ForceSink sink) override {
    const auto x = p.position();
    const auto r = p.radius();
    const auto off = c.neighbors->offsets();
    const auto nb = c.neighbors->neighbors();
    for (std::size_t i = 0; i + 1 < off.size(); ++i)
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::uint32_t j = nb[k];
        const Vec3 d = c.domain.displacement(x[i], x[j]);
        const double dist = d.norm();
        const double overlap = r[i] + r[j] - dist;
        if (overlap <= 0.0) continue;
        const Vec3 f = (k_ * overlap / dist) * d;
        sink.force[i] += f;
        sink.force[j] -= f;
      }
  }

 private:
  double k_;
};

/// Isotropic harmonic trap F = −k (x − centre): the harmonic oscillator of the integrator tests.
class HarmonicTrap final : public Effect {
 public:
  HarmonicTrap(double stiffness, const Vec3& centre) : k_(stiffness), centre_(centre) {}
  std::string name() const override { return "harmonic trap"; }
  void add_forces(const StepContext&, const ParticleStore& p, ForceSink sink) override {
    for (std::size_t i = 0; i < p.size(); ++i) sink.force[i] -= k_ * (p.position()[i] - centre_);
  }

 private:
  double k_;
  Vec3 centre_;
};

/// A constant torque on every particle.
class ConstantTorque final : public Effect {
 public:
  explicit ConstantTorque(const Vec3& torque) : torque_(torque) {}
  std::string name() const override { return "constant torque"; }
  FieldSet required_fields() const override {
    return OptionalField::torque | OptionalField::orientation;
  }
  void add_forces(const StepContext&, const ParticleStore& p, ForceSink sink) override {
    for (std::size_t i = 0; i < p.size(); ++i) sink.torque[i] += torque_;
  }

 private:
  Vec3 torque_;
};

}  // namespace clog::testing

namespace clog::testing {

/// A constant force on every particle.
class ConstantForce final : public Effect {
 public:
  explicit ConstantForce(const Vec3& force) : force_(force) {}
  std::string name() const override { return "constant force"; }
  void add_forces(const StepContext&, const ParticleStore& p, ForceSink sink) override {
    for (std::size_t i = 0; i < p.size(); ++i) sink.force[i] += force_;
  }

 private:
  Vec3 force_;
};

/// No force, only a stable time step (for the time-step choices of the scheduler and Simulation).
class StableStepOnly final : public Effect {
 public:
  explicit StableStepOnly(double step) : step_(step) {}
  std::string name() const override { return "stable step only"; }
  std::optional<double> stable_time_step(const ParticleStore&) const override { return step_; }
  void add_forces(const StepContext&, const ParticleStore&, ForceSink) override {}

 private:
  double step_;
};

}  // namespace clog::testing
