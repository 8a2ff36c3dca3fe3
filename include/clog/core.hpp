#pragma once
/// @file
/// @defgroup core clog::core
/// The particle engine: particle store, domain and walls, neighbour search, effects and their
/// scheduler, velocity-Verlet integration, inlet injection and outlet removal, errors, units,
/// timers and progress. Every other module builds on it.

#include "clog/core/domain.hpp"
#include "clog/core/effect.hpp"
#include "clog/core/effect_scheduler.hpp"
#include "clog/core/error.hpp"
#include "clog/core/gas_properties.hpp"
#include "clog/core/inlet_injector.hpp"
#include "clog/core/integrator.hpp"
#include "clog/core/multi_rate.hpp"
#include "clog/core/neighbor_list.hpp"
#include "clog/core/outlet.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/particle_store.hpp"
#include "clog/core/progress.hpp"
#include "clog/core/run_schedule.hpp"
#include "clog/core/rng.hpp"
#include "clog/core/serialization.hpp"
#include "clog/core/simulation.hpp"
#include "clog/core/stop_request.hpp"
#include "clog/core/timer_table.hpp"
#include "clog/core/units.hpp"
#include "clog/core/vec3.hpp"
#include "clog/core/wall.hpp"
