# The world model and its loading: YAML world files, assimp meshes, primitives, generators.
add_library(hoverguard_world
  world_model.cc
)
target_include_directories(hoverguard_world PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_world PUBLIC Eigen3::Eigen)
