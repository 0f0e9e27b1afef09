# Injected faults (src/faults/, src/vehicle/vehicle_faults.h): each fault in the loop, the
# mission file's faults and their refusals, summaries, determinism and batch variation.
hoverguard_add_test(fault_loop_test fault_loop_test.cc hoverguard_mission)
hoverguard_add_test(fault_mission_test fault_mission_test.cc hoverguard_mission_io hoverguard_batch
  nlohmann_json::nlohmann_json)
target_compile_definitions(fault_mission_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
