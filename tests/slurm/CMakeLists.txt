# A real one-node Slurm: the job-array script, 4 shards, merge == single machine (slurm_test.sh).
add_test(NAME slurm_job_array
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:hoverguard> ${HOVERGUARD_ROOT})
set_tests_properties(slurm_job_array PROPERTIES TIMEOUT 600 LABELS slurm RUN_SERIAL TRUE)
