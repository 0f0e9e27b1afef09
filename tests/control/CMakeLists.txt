foreach(name parameter_checks chi_function chi_properties sigma_filter reference_modification
             reference_filter velocity_controller inner_rate_loop external_force_observer
             section_v_pilot multi_plane_avoidance braking_envelope pilot plane_merge
             reference_bound)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_control)
endforeach()
# The avoidance laws (control/avoidance_law.h implementations).
foreach(name hua_law no_avoidance_law wall_law)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_control)
endforeach()
