clog_add_test_suite(contact
  SOURCES
    test_jkr.cpp
    test_dmt.cpp
    test_impacts.cpp
    test_resistance.cpp
    test_history_stability.cpp
    test_multi_rate.cpp
    test_contact_batch.cpp
  LIBS clog::contact clog::io)
