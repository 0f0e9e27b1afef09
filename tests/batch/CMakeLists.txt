# Monte Carlo batch support (hoverguard_batch_support): statistics, JUnit XML, runs.jsonl.
foreach(name batch_statistics junit_writer runs_journal)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_batch_support)
endforeach()
hoverguard_add_test(batch_runner_test batch_runner_test.cc hoverguard_batch nlohmann_json::nlohmann_json)
target_compile_definitions(batch_runner_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
# The telemetry measures of the paired comparison (stuck, RMS jerk).
hoverguard_add_test(run_metrics_test run_metrics_test.cc hoverguard_batch)
# The paired comparison of laws (batch.laws): pairing, journal, resume, merge, by_law, JUnit.
hoverguard_add_test(paired_laws_test paired_laws_test.cc hoverguard_batch nlohmann_json::nlohmann_json)
target_compile_definitions(paired_laws_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
# The sweep (hoverguard sweep): critical speeds, grid and ranges, paired cells, resume, jobs, the
# attribution of collisions, and bad input through the command line (exit 2).
hoverguard_add_test(sweep_critical_speed_test sweep_critical_speed_test.cc hoverguard_batch_support)
hoverguard_add_test(sweep_grid_test sweep_grid_test.cc hoverguard_batch)
target_compile_definitions(sweep_grid_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
hoverguard_add_test(sweep_runner_test sweep_runner_test.cc hoverguard_batch nlohmann_json::nlohmann_json)
target_compile_definitions(sweep_runner_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
hoverguard_add_test(sweep_command_test sweep_command_test.cc)
target_compile_definitions(sweep_command_test PRIVATE
  HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>" HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
target_include_directories(sweep_command_test PRIVATE ${HOVERGUARD_ROOT})
add_dependencies(sweep_command_test hoverguard)
# Kill and disk faults on the real binary: SIGKILL at random moments, then --resume; a full disk.
foreach(name kill_resume disk_full)
  hoverguard_add_test(${name}_test ${name}_test.cc nlohmann_json::nlohmann_json)
  target_compile_definitions(${name}_test PRIVATE HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>"
    HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
  target_include_directories(${name}_test PRIVATE ${HOVERGUARD_ROOT})
  add_dependencies(${name}_test hoverguard)
endforeach()
