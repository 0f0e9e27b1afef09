# Section V: the single-wall closed loop, the paper's simulations, their report.
find_package(nlohmann_json 3 REQUIRED)
add_library(hoverguard_paper
  wall_sensing.cc
  wall_judge.cc
  trace_recorder.cc
  wall_simulation.cc
  paper_simulations.cc
  phase_analysis.cc
  paper_report.cc
)
target_include_directories(hoverguard_paper PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_paper
  PUBLIC hoverguard_loop hoverguard_control hoverguard_vehicle
  PRIVATE hoverguard_output nlohmann_json::nlohmann_json)
