# The closed loop (src/loop) and its seams: regression against the tree before the split,
# snapshot and restore, the law registry.
hoverguard_add_test(regression_test regression_test.cc hoverguard_mission_io hoverguard_paper
  nlohmann_json::nlohmann_json)
target_compile_definitions(regression_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
hoverguard_add_test(closed_loop_test closed_loop_test.cc hoverguard_mission_io hoverguard_paper
  nlohmann_json::nlohmann_json)
target_compile_definitions(closed_loop_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
hoverguard_add_test(optical_flow_mission_test optical_flow_mission_test.cc hoverguard_mission_io)
target_compile_definitions(optical_flow_mission_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}"
  HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>")
add_dependencies(optical_flow_mission_test hoverguard)
