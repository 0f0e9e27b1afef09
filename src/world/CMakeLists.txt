# The world model and its loading: YAML world files, assimp meshes, primitives, generators.
# yaml-cpp, assimp and libpng are private: consumers of hoverguard_world never see their headers.
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)
find_package(spdlog REQUIRED)
find_package(PNG REQUIRED)

add_library(hoverguard_world
  world_model.cc
  primitives.cc
  frames.cc
  generators.cc
  mesh_import.cc
  mesh_header_check.cc
  isolated_run.cc
  file_status.cc
  grid_image.cc
  terrain.cc
  world_limits.cc
  world_loader.cc
  load_error.cc
  yaml_reader.cc
)
target_include_directories(hoverguard_world PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_world
  PUBLIC Eigen3::Eigen
  PRIVATE hoverguard_parameter_checks yaml-cpp assimp::assimp spdlog::spdlog PNG::PNG)
