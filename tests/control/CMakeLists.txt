foreach(name parameter_checks chi_function chi_properties sigma_filter reference_modification
             reference_filter velocity_controller inner_rate_loop external_force_observer
             section_v_pilot multi_plane_avoidance braking_envelope pilot plane_merge
             reference_bound law_scenes)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_control)
endforeach()
hoverguard_add_test(ac_avoid_math_test ac_avoid_math_test.cc hoverguard_control)
hoverguard_add_test(ac_avoid_boundary_test ac_avoid_boundary_test.cc hoverguard_control)
hoverguard_add_test(ac_avoid_law_test ac_avoid_law_test.cc hoverguard_control)
hoverguard_add_test(ac_avoid_velocity_test ac_avoid_velocity_test.cc hoverguard_control)
foreach(name small_qp cbf_law cbf_composite_law)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_control)
endforeach()
hoverguard_add_test(px4_formulas_test px4_formulas_test.cc hoverguard_control)
hoverguard_add_test(px4_cp_test px4_cp_test.cc hoverguard_control)
hoverguard_add_test(px4_cp_velocity_test px4_cp_velocity_test.cc hoverguard_control)
# The avoidance laws (control/avoidance_law.h implementations).
foreach(name hua_law no_avoidance_law wall_law)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_control)
endforeach()
