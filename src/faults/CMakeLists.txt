# Injected faults (issue 14; README "Faults"): the mission file's `faults:` (configuration and
# its YAML reader), the perception decorator, the summary's record. The vehicle faults' model
# (gusts, thrust losses) is src/vehicle/vehicle_faults.h, which the loop reads.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
add_library(hoverguard_faults
  fault_config.cc
  fault_perception.cc
  fault_report.cc
  fault_reader.cc
)
target_include_directories(hoverguard_faults PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_faults
  PUBLIC hoverguard_loop hoverguard_vehicle hoverguard_sensing hoverguard_world
  PRIVATE hoverguard_parameter_checks nlohmann_json::nlohmann_json yaml-cpp)
