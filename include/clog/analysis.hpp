#pragma once
/// @file
/// @defgroup analysis clog::analysis
/// The measurements through which the paper reads a simulation (Sec. III): permeability and the
/// clogging monitor (N*, N_dep), capture efficiency by test particles (SUNDIALS ARKODE), Voronoi
/// local volume fraction (voro++), the paper's fits with uncertainties, and the dimensionless
/// groups St, Re, κ_q, Ad with their inverses.

#include "clog/analysis/analytic_flow.hpp"
#include "clog/analysis/capture_efficiency.hpp"
#include "clog/analysis/deposit.hpp"
#include "clog/analysis/dimensionless.hpp"
#include "clog/analysis/electric_field.hpp"
#include "clog/analysis/fit.hpp"
#include "clog/analysis/permeability.hpp"
#include "clog/analysis/permeability_budget.hpp"
#include "clog/analysis/pore_clogging.hpp"
#include "clog/analysis/pore_crossing.hpp"
#include "clog/analysis/voronoi.hpp"
