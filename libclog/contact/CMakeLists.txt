clog_add_module(contact
  SOURCES
    contact_batch.cpp
    contact_effect.cpp
    contact_laws.cpp
    contact_model.cpp
    impact.cpp
    jkr.cpp
    material.cpp
  PUBLIC_DEPENDS clog::core)
