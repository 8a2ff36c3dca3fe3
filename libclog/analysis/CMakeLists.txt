clog_add_module(analysis
  SOURCES
    analytic_flow.cpp
    capture_efficiency.cpp
    deposit.cpp
    dimensionless.cpp
    electric_field.cpp
    fit.cpp
    permeability.cpp
    permeability_budget.cpp
    pore_clogging.cpp
    pore_crossing.cpp
    voronoi.cpp
  PUBLIC_DEPENDS clog::core clog::drag clog::electrostatics clog::fluid
  PRIVATE_DEPENDS SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared VoroPP::voropp
                  OpenMP::OpenMP_CXX
  PACKAGES "SUNDIALS 6" VoroPP "OpenMP COMPONENTS CXX")  # ARKODE; cmake/FindVoroPP.cmake
