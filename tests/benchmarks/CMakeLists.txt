# Google Benchmark executables. CTest runs each briefly to prove it runs, never to judge speed:
#   ./build/tests/benchmarks/flight_stack_benchmark          (full measurement)
find_package(benchmark REQUIRED)
add_executable(flight_stack_benchmark flight_stack_benchmark.cc)
target_link_libraries(flight_stack_benchmark PRIVATE hoverguard_paper benchmark::benchmark)
add_test(NAME flight_stack_benchmark_runs
         COMMAND flight_stack_benchmark --benchmark_min_time=0.001)
