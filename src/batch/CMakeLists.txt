# Monte Carlo batches (`hoverguard batch`). hoverguard_batch_support: the self-contained pieces,
# statistics (Wilson interval, percentiles), the JUnit XML writer and the runs.jsonl journal.
# nlohmann-json is private: consumers see only std types.
find_package(nlohmann_json 3 REQUIRED)
add_library(hoverguard_batch_support
  batch_statistics.cc
  critical_speed.cc
  junit_writer.cc
  runs_journal.cc
)
target_include_directories(hoverguard_batch_support PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_batch_support PRIVATE nlohmann_json::nlohmann_json)

# hoverguard_batch: the batch runner (TBB), its manifest and summary, shard merging, the run
# measures from telemetry (stuck, jerk) and the batch's JUnit cases.
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)  # the sweep reads its mission section and edits world files
add_library(hoverguard_batch
  batch_manifest.cc
  batch_summary.cc
  batch_runner.cc
  batch_merge.cc
  batch_report.cc
  run_metrics.cc
  sweep_grid.cc
  sweep_runner.cc
  envelope_table.cc
)
target_include_directories(hoverguard_batch PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_batch
  PUBLIC hoverguard_batch_support hoverguard_mission_io
  PRIVATE hoverguard_output TBB::tbb nlohmann_json::nlohmann_json yaml-cpp)
