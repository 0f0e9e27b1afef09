# Verdicts on messy, realistic geometry (a building exported as real tools export it), checked
# against brute force.
add_library(hoverguard_verdict_models STATIC building_model.cc)
target_include_directories(hoverguard_verdict_models PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_verdict_models PUBLIC Eigen3::Eigen)

hoverguard_add_test(house_flights_test house_flights_test.cc hoverguard_mission_io hoverguard_verdict_models)
hoverguard_add_test(terrain_flights_test terrain_flights_test.cc hoverguard_mission_io)
target_compile_definitions(terrain_flights_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
hoverguard_add_test(house_planes_open_loop_test house_planes_open_loop_test.cc hoverguard_mission_io hoverguard_verdict_models)
