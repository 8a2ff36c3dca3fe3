#include "clog/core/outlet.hpp"

#include "clog/core/serialization.hpp"

namespace clog {

std::size_t OutletCounter::remove_escaped(ParticleStore& particles, const Domain& domain) {
  const auto x = particles.position();
  auto flags = particles.flags();
  std::size_t left = 0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      if (domain.periodic(a)) continue;
      const int side = x[i][a] < domain.lo()[a] ? 0 : x[i][a] > domain.hi()[a] ? 1 : -1;
      if (side < 0) continue;
      ++count_[a][side];
      flags[i] |= flag_left_domain;
      ++left;
      break;
    }
  if (left) particles.remove_flagged(flag_left_domain);
  return left;
}

std::uint64_t OutletCounter::total() const {
  std::uint64_t t = 0;
  for (const auto& axis : count_) t += axis[0] + axis[1];
  return t;
}

void OutletCounter::save(BinaryWriter& out) const {
  out.write_tag("outlet");
  out.write(count_);
}

void OutletCounter::load(BinaryReader& in) {
  in.expect_tag("outlet");
  count_ = in.read<decltype(count_)>();
}

}  // namespace clog
