# Mission files (hoverguard_mission_io): the YAML loader and the stick-profile CSV reader.
foreach(name mission_loader stick_profile_csv)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_mission_io)
  target_compile_definitions(${name}_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
endforeach()

foreach(name collision_monitor plane_scoring)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_mission)
endforeach()
hoverguard_add_test(mission_runner_test mission_runner_test.cc hoverguard_mission nlohmann_json::nlohmann_json)
hoverguard_add_test(bundled_missions_test bundled_missions_test.cc hoverguard_mission_io)
target_compile_definitions(bundled_missions_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
hoverguard_add_test(oracle_perception_test oracle_perception_test.cc hoverguard_mission)
hoverguard_add_test(mission_bound_fields_test mission_bound_fields_test.cc hoverguard_mission_io)
target_compile_definitions(mission_bound_fields_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
hoverguard_add_test(oracle_missions_test oracle_missions_test.cc hoverguard_mission)
# The loop's mission seams: the law registry, the returns perception delivers.
hoverguard_add_test(law_registry_test law_registry_test.cc hoverguard_mission nlohmann_json::nlohmann_json)
hoverguard_add_test(sensing_returns_test sensing_returns_test.cc hoverguard_mission)
# What a run's reader needs (issue 10 item 4): clearances apart, goal status, intervention by obstacle.
hoverguard_add_test(run_diagnostics_test run_diagnostics_test.cc hoverguard_mission nlohmann_json::nlohmann_json)
