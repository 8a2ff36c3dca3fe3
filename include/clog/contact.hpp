#pragma once
/// @file
/// @defgroup contact clog::contact
/// Contact mechanics of adhesive microparticles: JKR normal force (or Hertz, or DMT) with
/// Marshall's damping and spring-dashpot-slider sliding, twisting and rolling resistance, for
/// particle–particle and particle–wall contacts (the paper's Eqs. 6–8), one law per slot of
/// ContactLaws.

#include "clog/contact/contact_effect.hpp"
#include "clog/contact/contact_laws.hpp"
#include "clog/contact/contact_model.hpp"
#include "clog/contact/damping.hpp"
#include "clog/contact/dmt.hpp"
#include "clog/contact/impact.hpp"
#include "clog/contact/jkr.hpp"
#include "clog/contact/material.hpp"
