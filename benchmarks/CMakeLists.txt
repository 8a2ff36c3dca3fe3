# Benchmarks. Plain executables timed with std::chrono (no Google Benchmark needed); they land in
# build/bin/ like every other executable.

# Neighbour-list build and pair traversal (compared with LAMMPS by benchmarks/run_neighbors.sh).
add_executable(clog_bench_neighbors neighbor_build.cpp)
target_link_libraries(clog_bench_neighbors PRIVATE clog::core)
# The source tree, so that the CSV header can name the commit (git rev-parse at run time).
target_compile_definitions(clog_bench_neighbors PRIVATE
  CLOG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clog_set_warnings(clog_bench_neighbors)
