find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(hoverguard hoverguard_main.cc exit_codes.cc paper_command.cc world_command.cc
  run_command.cc batch_command.cc sweep_command.cc replay_command.cc data_paths.cc)
target_link_libraries(hoverguard PRIVATE hoverguard_paper hoverguard_world hoverguard_mission_io
  hoverguard_batch hoverguard_report nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(hoverguard PRIVATE
  HOVERGUARD_SOURCE_DATA_DIR="${HOVERGUARD_ROOT}" HOVERGUARD_VERSION="${PROJECT_VERSION}")
