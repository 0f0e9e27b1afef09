hoverguard_add_test(hoverguard_cli_test hoverguard_cli_test.cc)
target_compile_definitions(hoverguard_cli_test PRIVATE
  HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>")
add_dependencies(hoverguard_cli_test hoverguard)
hoverguard_add_test(world_command_test world_command_test.cc)
target_compile_definitions(world_command_test PRIVATE
  HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>" HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
add_dependencies(world_command_test hoverguard)
target_include_directories(hoverguard_cli_test PRIVATE ${HOVERGUARD_ROOT})
target_include_directories(world_command_test PRIVATE ${HOVERGUARD_ROOT})
hoverguard_add_test(run_command_test run_command_test.cc hoverguard_mission nlohmann_json::nlohmann_json)
target_compile_definitions(run_command_test PRIVATE
  HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>" HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
target_include_directories(run_command_test PRIVATE ${HOVERGUARD_ROOT})
add_dependencies(run_command_test hoverguard)
hoverguard_add_test(batch_command_test batch_command_test.cc nlohmann_json::nlohmann_json)
target_compile_definitions(batch_command_test PRIVATE
  HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>" HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
target_include_directories(batch_command_test PRIVATE ${HOVERGUARD_ROOT})
add_dependencies(batch_command_test hoverguard)
hoverguard_add_test(exit_codes_test exit_codes_test.cc hoverguard_world)
target_sources(exit_codes_test PRIVATE ${HOVERGUARD_ROOT}/apps/exit_codes.cc)
target_compile_definitions(exit_codes_test PRIVATE HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>"
  HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}" HOVERGUARD_VERSION="${PROJECT_VERSION}")
target_include_directories(exit_codes_test PRIVATE ${HOVERGUARD_ROOT})
add_dependencies(exit_codes_test hoverguard)
