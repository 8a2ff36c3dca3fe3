#include "clog/contact/jkr.hpp"

#include "contact_kernel.hpp"

namespace clog::contact {

// The kernel's Newton solve (contact_kernel.hpp, jkr_root) with one lane; a guess of 0 starts cold.
double contact_radius_ratio(double overlap_ratio_value) {
  const double s = jkr_root(overlap_ratio_value, 0.0);
  return s * s;
}

double contact_radius_root(double overlap_ratio_value, double guess_root) {
  return jkr_root(overlap_ratio_value, guess_root);
}

}  // namespace clog::contact
