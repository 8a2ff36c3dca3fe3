#pragma once
/// @file
/// clog::coupling: interpolation of the gas to particles, deposition kernels, the two-way CFD-DEM step.
#include "clog/coupling/coupled_simulation.hpp"
#include "clog/coupling/deposition.hpp"
#include "clog/coupling/grid_gas_sampler.hpp"
#include "clog/coupling/two_way_coupling.hpp"
