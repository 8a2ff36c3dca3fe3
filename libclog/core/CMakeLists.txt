clog_add_module(core
  SOURCES
    domain.cpp
    effect_scheduler.cpp
    error.cpp
    inlet_injector.cpp
    integrator.cpp
    multi_rate.cpp
    neighbor_list.cpp
    outlet.cpp
    particle_store.cpp
    progress.cpp
    run_schedule.cpp
    simulation.cpp
    stop_request.cpp
    timer_table.cpp
    wall.cpp
  PUBLIC_DEPENDS Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX
  PACKAGES "Eigen3 3.4 NO_MODULE" "fmt 9" "OpenMP COMPONENTS CXX")
