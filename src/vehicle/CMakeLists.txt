# Vehicle model: parameters, external forces (gravity, drag, wind), actuator limits, dynamics (1)-(4).
add_library(hoverguard_vehicle
  vehicle_params.cc
  external_force.cc
  actuator_limits.cc
  rigid_body_dynamics.cc
  flight_stack_config.cc
  controller_input.cc
  vehicle_faults.cc
)
target_include_directories(hoverguard_vehicle PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_vehicle PUBLIC hoverguard_control Eigen3::Eigen)
