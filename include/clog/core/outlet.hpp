#pragma once
/// @file
/// Removal of particles that leave through an open face, with a count per face.

#include <array>
#include <cstdint>

#include "clog/core/domain.hpp"
#include "clog/core/particle_store.hpp"

namespace clog {

class BinaryWriter;
class BinaryReader;

/// Particles whose centre lies beyond an open (non-periodic) face of the domain are flagged
/// flag_left_domain, counted against that face and removed.
class OutletCounter {
 public:
  /// Removes the particles that have left; returns how many.
  std::size_t remove_escaped(ParticleStore& particles, const Domain& domain);
  /// Particles that left through the face at lo (side 0) or hi (side 1) of axis a.
  std::uint64_t count(int axis, int side) const { return count_[axis][side]; }
  std::uint64_t total() const;

  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  std::array<std::array<std::uint64_t, 2>, 3> count_{};
};

}  // namespace clog
