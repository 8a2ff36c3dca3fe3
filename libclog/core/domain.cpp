#include "clog/core/domain.hpp"

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/serialization.hpp"

namespace clog {

Domain::Domain(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic)
    : lo_(lo), hi_(hi), length_(hi - lo), periodic_(periodic) {
  static constexpr const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    require_finite("Domain", fmt::format("lo.{}", names[a]), lo[a]);
    require_finite("Domain", fmt::format("hi.{}", names[a]), hi[a]);
    if (!(hi[a] > lo[a]))
      throw_out_of_range("Domain", fmt::format("hi.{}", names[a]), hi[a],
                         fmt::format("hi.{0} > lo.{0} = {1}", names[a], lo[a]));
    inv_length_[a] = 1.0 / length_[a];
  }
}

void Domain::save(BinaryWriter& out) const {
  out.write_tag("domain");
  out.write(lo_);
  out.write(hi_);
  out.write(periodic_);
}

void Domain::check_matches(BinaryReader& in) const {
  in.expect_tag("domain");
  const auto lo = in.read<Vec3>();
  const auto hi = in.read<Vec3>();
  const auto periodic = in.read<std::array<bool, 3>>();
  if (lo != lo_ || hi != hi_ || periodic != periodic_)
    throw Error("Domain: the checkpoint was written for another domain (bounds or periodicity differ)");
}

}  // namespace clog
