# control: embeddable flight code. Eigen only, nothing else of ours or anyone's.
add_library(hoverguard_control
  parameter_checks.cc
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
  hua_law.cc
  no_avoidance_law.cc
  wall_law.cc
)
target_include_directories(hoverguard_control PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_control PUBLIC Eigen3::Eigen)
