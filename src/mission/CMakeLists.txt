# Missions in cluttered worlds: configuration, the multi-rate runner, FCL validation, summaries.
find_package(nlohmann_json 3 REQUIRED)
add_library(hoverguard_mission
  mission_config.cc
  collision_monitor.cc
  oracle_perception.cc
  lidar_perception.cc
  scan_returns.cc
  lidar_sensing.cc
  oracle_sensing.cc
  flow_sensing.cc
  pilot_stick.cc
  mission_judge.cc
  telemetry_recorder.cc
  goal_status.cc
  intervention_attribution.cc
  plane_scoring_observer.cc
  law_registry.cc
  mission_runner.cc
  plane_scoring.cc
  mission_report.cc
  mission_variation.cc
)
target_include_directories(hoverguard_mission PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_mission
  PUBLIC hoverguard_faults hoverguard_loop hoverguard_control hoverguard_vehicle hoverguard_sensing hoverguard_validation hoverguard_world
  PRIVATE hoverguard_output nlohmann_json::nlohmann_json)

# Mission files: the YAML mission loader and the stick-profile CSV reader (schema in
# worlds/README.md). yaml-cpp is private: consumers see only MissionConfig.
find_package(yaml-cpp REQUIRED)
add_library(hoverguard_mission_io
  mission_loader.cc
  stick_profile_csv.cc
)
target_include_directories(hoverguard_mission_io PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_mission_io
  PUBLIC hoverguard_mission
  PRIVATE yaml-cpp)
