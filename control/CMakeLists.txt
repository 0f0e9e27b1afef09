# control: embeddable flight code. Eigen only, nothing else of ours or anyone's.

# The checks every Validate() uses (RequirePositive, FormatValue, ...): the standard library
# only, so the world and the judge validate their parameters without linking the flight code.
add_library(hoverguard_parameter_checks parameter_checks.cc)
target_include_directories(hoverguard_parameter_checks PUBLIC ${HOVERGUARD_ROOT})

add_library(hoverguard_control
  chi_function.cc
  chi_properties.cc
  sigma_filter.cc
  reference_modification.cc
  reference_filter.cc
  velocity_controller.cc
  inner_rate_loop.cc
  external_force_observer.cc
  section_v_pilot.cc
  plane_merge.cc
  reference_bound.cc
  multi_plane_avoidance.cc
  braking_envelope.cc
  pilot.cc
  avoidance_law.cc
  ac_avoid_math.cc ac_avoid_boundary.cc ac_avoid_velocity.cc ac_avoid_law.cc
  small_qp.cc cbf_law.cc cbf_composite_law.cc
  px4_params.cc px4_obstacle_map.cc px4_collision_prevention.cc px4_collision_prevention_velocity.cc px4_stick_acceleration.cc px4_cp_law.cc px4_cp_velocity_law.cc
  hua_law.cc
  no_avoidance_law.cc
  wall_law.cc
)
target_include_directories(hoverguard_control PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_control PUBLIC hoverguard_parameter_checks Eigen3::Eigen)
