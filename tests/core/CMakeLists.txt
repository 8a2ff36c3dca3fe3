clog_add_test_suite(core
  SOURCES
    test_domain_walls.cpp
    test_effects.cpp
    test_errors.cpp
    test_inlet_outlet.cpp
    test_integrator.cpp
    test_neighbor_list.cpp
    test_particle_store.cpp
    test_progress.cpp
    test_run_schedule.cpp
    test_stop_request.cpp
  LIBS clog::core)
