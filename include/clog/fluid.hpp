#pragma once
/// @file
/// clog::fluid: the volume-averaged incompressible gas on a staggered grid (paper Eqs. 1–2).
#include "clog/fluid/fields.hpp"
#include "clog/fluid/flow_boundaries.hpp"
#include "clog/fluid/cylinder_array.hpp"
#include "clog/fluid/gas_solver.hpp"
#include "clog/fluid/multigrid_cg.hpp"
#include "clog/fluid/staggered_grid.hpp"
#include "clog/fluid/velocity_stencil.hpp"
#include "clog/fluid/z_invariant_steady.hpp"
