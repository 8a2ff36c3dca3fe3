clog_add_module(coupling
  SOURCES
    deposition.cpp
    grid_gas_sampler.cpp
    coupled_simulation.cpp
    two_way_coupling.cpp
  PUBLIC_DEPENDS clog::core clog::fluid clog::drag)
