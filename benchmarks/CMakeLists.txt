# Benchmarks. Plain executables timed with std::chrono (no Google Benchmark needed); they land in
# build/bin/ like every other executable.

# One benchmark executable; CLOG_SOURCE_DIR lets the CSV header name the commit (git rev-parse at
# run time).
# One that needs a module switched off is left out.
function(clog_add_benchmark name source library)
  clog_modules_missing(missing ${library} clog::io)
  if(missing)
    message(STATUS "benchmarks: ${name} left out: it needs ${missing}")
    return()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${library} clog::io)  # clog::io: the shared command line
  target_compile_definitions(${name} PRIVATE CLOG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  clog_set_warnings(${name})
endfunction()

# Neighbour-list build and pair traversal (compared with LAMMPS by benchmarks/run_neighbors.sh).
clog_add_benchmark(clog_bench_neighbors neighbor_build.cpp clog::core)

# Contact effect in a dense adhesive cake (compared with LAMMPS by benchmarks/run_contact.sh).
clog_add_benchmark(clog_bench_contact contact_cake.cpp clog::contact)

# Accuracy of the effective restitution against the time step, and its cost in wall time.
clog_add_benchmark(clog_bench_restitution restitution_accuracy.cpp clog::contact)

# Electrostatic field methods: time against N (direct sum, PME) and the price of accuracy (Ewald,
# PME against a 1e-12 Ewald reference); run by benchmarks/run_field.sh.
clog_add_benchmark(clog_bench_field field_methods.cpp clog::electrostatics)

# Analysis: capture efficiency against ARKODE tolerance (η error and wall time, 300 test
# particles) and the Voronoi local volume fraction against N; run by benchmarks/run_analysis.sh.
clog_add_benchmark(clog_bench_analysis analysis_methods.cpp clog::analysis)

# Reuse of work while the deposited cake barely moves (StaticCakeField, FMM tree reuse); run by
# benchmarks/run_field.sh.
clog_add_benchmark(clog_bench_field_reuse field_reuse.cpp clog::electrostatics)

# Gas solver: time per pressure solve and per fluid step on the paper's pore (h = 2, 1, 0.5 r_p;
# 1 and 2 threads) and the cylinder-array drag error against cells per diameter (Sangani &
# Acrivos 1982); run by benchmarks/run_fluid.sh.
clog_add_benchmark(clog_bench_fluid fluid_solver.cpp clog::fluid)
