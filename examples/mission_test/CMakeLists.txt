# A downstream project that asserts collision-free flight in its own CI with the installed
# hoverguard: one mission test (a batch under --assert-no-collision, JUnit written) and a small
# program on hoverguard::sim.
cmake_minimum_required(VERSION 3.20)
project(hoverguard_mission_test_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(hoverguard 0.2 REQUIRED COMPONENTS sim)
enable_testing()

# The mission names the installed world by its absolute path.
configure_file(wall_oracle.yaml.in ${CMAKE_CURRENT_BINARY_DIR}/wall_oracle.yaml @ONLY)

# 4 varied runs of it (its batch: section), one job.
hoverguard_add_mission_test(NAME wall_collision_free
  MISSION ${CMAKE_CURRENT_BINARY_DIR}/wall_oracle.yaml RUNS 4 SEED 7 JOBS 1)
# The same runs flown by another law (LAW: `hoverguard batch --law`).
hoverguard_add_mission_test(NAME wall_collision_free_cbf
  MISSION ${CMAKE_CURRENT_BINARY_DIR}/wall_oracle.yaml RUNS 2 LAW cbf SEED 7 JOBS 1)

add_executable(fly_mission fly_mission.cc)
target_link_libraries(fly_mission PRIVATE hoverguard::sim)
add_test(NAME fly_mission_verdict
  COMMAND fly_mission ${CMAKE_CURRENT_BINARY_DIR}/wall_oracle.yaml)
