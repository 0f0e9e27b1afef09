# Ground truth (FCL BVHs): clearance, closest points and collisions against the world model.
# FCL stays private: no public header includes it.
find_package(fcl 0.7 REQUIRED)
find_package(spdlog REQUIRED)
add_library(hoverguard_validation
  point_triangle.cc
  vehicle_shape.cc
  skip_rule.cc
  ground_truth.cc
)
target_include_directories(hoverguard_validation PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_validation
  PUBLIC hoverguard_world Eigen3::Eigen
  PRIVATE hoverguard_parameter_checks fcl spdlog::spdlog
)
