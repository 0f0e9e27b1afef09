set(WORLD_TEST_DEFINITIONS HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
find_package(PNG REQUIRED)
foreach(name world_model primitives frames generators mesh_import mesh_header_check isolated_run world_loader
             world_limits mesh_assets grid_image terrain terrain_assets)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_world)
  target_compile_definitions(${name}_test PRIVATE ${WORLD_TEST_DEFINITIONS})
endforeach()
# Writes and reads PNG grid files itself.
target_link_libraries(grid_image_test PRIVATE PNG::PNG)
target_link_libraries(terrain_assets_test PRIVATE PNG::PNG)
