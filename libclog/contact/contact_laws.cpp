#include "clog/contact/contact_laws.hpp"

#include <string>

#include <fmt/format.h>

#include "clog/core/error.hpp"

namespace clog::contact {

namespace {

// "<who>: <slot> = <value> is not a model (valid: <choices>)" for an enum value out of its range.
[[noreturn]] void throw_no_model(std::string_view who, std::string_view slot, int value, std::string_view choices) {
  throw Error(fmt::format("{}: {} = {} is not a model (valid: {})", who, slot, value, choices));
}

}  // namespace

std::string_view name(NormalModel model) {
  switch (model) {
    case NormalModel::hertz: return "hertz";
    case NormalModel::jkr: return "jkr";
    case NormalModel::dmt: return "dmt";
  }
  return "(not a normal model)";
}

NormalModel normal_model_from_name(std::string_view keyword, std::string_view who) {
  for (NormalModel m : {NormalModel::hertz, NormalModel::jkr, NormalModel::dmt})
    if (keyword == name(m)) return m;
  throw Error(fmt::format("{}: '{}' is not a normal model (valid: hertz, jkr, dmt)", who, keyword));
}

void ContactLaws::validate(std::string_view who) const {
  // Each slot holds one of its enumerators (a value cast from an integer may not).
  if (normal != NormalModel::hertz && normal != NormalModel::jkr && normal != NormalModel::dmt)
    throw_no_model(who, "normal", int(normal), "hertz, jkr, dmt");
  if (damping != DampingModel::none && damping != DampingModel::restitution)
    throw_no_model(who, "damping", int(damping), "none, restitution");
  if (tangential != TangentialModel::none && tangential != TangentialModel::mindlin)
    throw_no_model(who, "tangential", int(tangential), "none, mindlin");
  if (twisting != TwistingModel::none && twisting != TwistingModel::marshall)
    throw_no_model(who, "twisting", int(twisting), "none, marshall");
  if (rolling != RollingModel::none && rolling != RollingModel::marshall)
    throw_no_model(who, "rolling", int(rolling), "none, marshall");
  // The rolling stiffness 4 F_C â^{3/2} is the JKR neck's (contact_laws.hpp).
  if (rolling == RollingModel::marshall && normal != NormalModel::jkr)
    throw Error(fmt::format("{}: rolling = marshall needs normal = jkr (its stiffness 4 F_C â^(3/2) is the JKR "
                            "neck's), got normal = {} (valid with it: rolling = none)",
                            who, name(normal)));
}

}  // namespace clog::contact
