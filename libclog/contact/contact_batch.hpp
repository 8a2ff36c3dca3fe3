#pragma once
/// @file
/// The pair loop's contacts evaluated Lanes::size() at a time (four with AVX2): the loop finds the
/// touching pairs one by one and adds each to a ContactBatch; a full batch gathers its pairs'
/// kinematics, constants and history into lanes, evaluates the contact kernel once for all of them
/// (contact_kernel.hpp) and hands back each pair's force and torques. Private to the contact
/// module.

#include <array>
#include <cstdint>
#include <span>

#include "clog/contact/contact_laws.hpp"
#include "clog/contact/contact_model.hpp"
#include "clog/core/vec3.hpp"
#include "lanes.hpp"

namespace clog::contact {

/// What a batch reads: the particles' motion and the list slots' constants and history.
struct BatchInputs {
  std::span<const Vec3> velocity, angular_velocity;
  std::span<const double> radius;
  std::span<const ContactConstants> constants;  ///< per list slot
  std::span<ContactState> history;              ///< per list slot: advanced by evaluate
};

/// Touching pairs of one thread waiting for their evaluation (no allocation: it lives on the
/// stack).
class ContactBatch {
 public:
  static constexpr std::size_t width = Lanes::size();
  /// A pair of the list: particles i and j, list slot k.
  struct Pair {
    std::uint32_t i, j, k;
  };

  /// Adds a touching pair with the displacement d = x_i − x_j of its centres and the sum of its
  /// radii (at most `width`: a full batch is evaluated, delivered and cleared).
  void add(Pair pair, const Vec3& displacement, double touch) {
    const std::size_t lane = size_++;
    pairs_[lane] = pair;
    for (int axis = 0; axis < 3; ++axis) displacement_[axis][lane] = displacement[axis];
    touch_[lane] = touch;
  }
  std::size_t size() const { return size_; }
  bool full() const { return size_ == width; }
  void clear() { size_ = 0; }

  /// Evaluates the pending pairs with normal model N over dt (evaluate_contact<N> of each); with
  /// `advance` their history in `in.history` is advanced, else it is left as it was (the forces of
  /// the present state).
  template <NormalModel N>
  void evaluate(const ContactLaws& laws, const BatchInputs& in, double dt, bool advance);

  /// Calls f(pair, force on i, torque on i, torque on j) for each evaluated pair, in the order
  /// added.
  template <class F>
  void deliver(F&& f) const {
    for (std::size_t lane = 0; lane < size_; ++lane) {
      const auto at = [&](const std::array<std::array<double, width>, 3>& a) {
        return Vec3(a[0][lane], a[1][lane], a[2][lane]);
      };
      f(pairs_[lane], at(force_), at(torque_i_), at(torque_j_));
    }
  }

 private:
  std::array<Pair, width> pairs_;
  std::size_t size_ = 0;
  alignas(64) std::array<std::array<double, width>, 3> displacement_;
  alignas(64) std::array<double, width> touch_;
  alignas(64) std::array<std::array<double, width>, 3> force_, torque_i_, torque_j_;
};

}  // namespace clog::contact
