# Google Benchmark executables. CTest runs each briefly to prove it runs, never to judge speed:
#   ./build/tests/benchmarks/flight_stack_benchmark          (full measurement)
find_package(benchmark REQUIRED)
add_executable(flight_stack_benchmark flight_stack_benchmark.cc)
target_link_libraries(flight_stack_benchmark PRIVATE hoverguard_paper benchmark::benchmark)
add_test(NAME flight_stack_benchmark_runs
         COMMAND flight_stack_benchmark --benchmark_min_time=0.001)
#   ./build/tests/benchmarks/ground_truth_benchmark          (judge: clearance and collisions)
add_executable(ground_truth_benchmark ground_truth_benchmark.cc)
target_link_libraries(ground_truth_benchmark PRIVATE hoverguard_validation hoverguard_world benchmark::benchmark)
add_test(NAME ground_truth_benchmark_runs
         COMMAND ground_truth_benchmark --benchmark_min_time=0.001)

#   ./build/tests/benchmarks/lidar_benchmark                 (lidar scan vs bare Embree, BVH build)
find_package(embree 3 REQUIRED)  # the bare-Embree reference loops call Embree directly
add_executable(lidar_benchmark lidar_benchmark.cc)
target_link_libraries(lidar_benchmark PRIVATE hoverguard_sensing embree benchmark::benchmark)
target_compile_definitions(lidar_benchmark PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
add_test(NAME lidar_benchmark_runs
         COMMAND lidar_benchmark --benchmark_min_time=0.001)

#   ./build/tests/benchmarks/local_map_benchmark             (local map vs OctoMap insertPointCloud)
find_package(octomap REQUIRED)
add_executable(local_map_benchmark local_map_benchmark.cc)
target_link_libraries(local_map_benchmark PRIVATE hoverguard_sensing ${OCTOMAP_LIBRARIES} benchmark::benchmark)
target_include_directories(local_map_benchmark SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# The plain-OctoMap reference costs seconds per scan: run one iteration of each.
add_test(NAME local_map_benchmark_runs
         COMMAND local_map_benchmark --benchmark_min_time=0.001 --benchmark_filter=LocalMap)

#   ./build/tests/benchmarks/plane_benchmark                 (plane extraction + tracking, 50 trunks)
add_executable(plane_benchmark plane_benchmark.cc)
target_link_libraries(plane_benchmark PRIVATE hoverguard_sensing benchmark::benchmark)
add_test(NAME plane_benchmark_runs COMMAND plane_benchmark --benchmark_min_time=0.001)

#   ./build/tests/benchmarks/mission_benchmark               (the default forest mission, full stack and oracle)
add_executable(mission_benchmark mission_benchmark.cc)
target_link_libraries(mission_benchmark PRIVATE hoverguard_mission_io benchmark::benchmark)
target_compile_definitions(mission_benchmark PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
add_test(NAME mission_benchmark_runs
         COMMAND mission_benchmark --benchmark_min_time=0.001 --benchmark_filter=Oracle)

#   ./build/tests/benchmarks/ac_avoid_benchmark              (ArduPilot simple avoidance: tick, full-scan Deliver)
add_executable(ac_avoid_benchmark ac_avoid_benchmark.cc)
target_link_libraries(ac_avoid_benchmark PRIVATE hoverguard_control benchmark::benchmark)
add_test(NAME ac_avoid_benchmark_runs COMMAND ac_avoid_benchmark --benchmark_min_time=0.001)
#   ./build/tests/benchmarks/cbf_benchmark                   (cbf, cbf_composite: tick with 50 planes, QP, Deliver)
add_executable(cbf_benchmark cbf_benchmark.cc)
target_link_libraries(cbf_benchmark PRIVATE hoverguard_control benchmark::benchmark)
add_test(NAME cbf_benchmark_runs COMMAND cbf_benchmark --benchmark_min_time=0.001)
#   ./build/tests/benchmarks/px4_cp_benchmark                (px4_cp, px4_cp_velocity: a control tick, Deliver of a full scan)
add_executable(px4_cp_benchmark px4_cp_benchmark.cc)
target_link_libraries(px4_cp_benchmark PRIVATE hoverguard_control benchmark::benchmark)
add_test(NAME px4_cp_benchmark_runs COMMAND px4_cp_benchmark --benchmark_min_time=0.001)
