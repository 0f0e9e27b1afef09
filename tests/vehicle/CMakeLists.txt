foreach(name vehicle_params external_force actuator_limits rigid_body_dynamics)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_vehicle)
endforeach()
