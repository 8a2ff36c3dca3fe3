clog_add_test_suite(electrostatics
  SOURCES
    test_direct_sum.cpp
    test_ewald.cpp
    test_field_method.cpp
    test_fmm.cpp
    test_fmm_operators.cpp
    test_hard_cases.cpp
    test_image_treatment.cpp
    test_p2p_kernel.cpp
    test_slab.cpp
    test_static_cake.cpp
  LIBS clog::electrostatics clog::analysis)
# test_fmm_operators.cpp and test_p2p_kernel.cpp test internal parts (libclog/electrostatics/*.hpp).
if(TARGET clog_tests_electrostatics)
  target_include_directories(clog_tests_electrostatics PRIVATE ${PROJECT_SOURCE_DIR}/libclog/electrostatics)
endif()
