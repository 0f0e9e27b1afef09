# hoverguard_add_mission_test(NAME name MISSION file RUNS n [LAW law] [SEED s] [JOBS j])
#
# Registers a ctest that flies `n` runs of the mission (its `batch:` section says what varies)
# with the installed `hoverguard batch ... --assert-no-collision` and passes only when every run
# is collision-free and none failed (exit 0; 3 otherwise, 2 for a bad mission). Writes
# <build>/hoverguard/<name>/ (summary.json, runs.jsonl) and <build>/hoverguard/<name>.junit.xml
# for the CI's test report. A missing mission file fails at configure time, naming it.
function(hoverguard_add_mission_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;MISSION;RUNS;LAW;SEED;JOBS" "")
  if(arg_KEYWORDS_MISSING_VALUES)
    message(FATAL_ERROR "hoverguard_add_mission_test: ${arg_KEYWORDS_MISSING_VALUES} given without a value")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "hoverguard_add_mission_test: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  foreach(required NAME MISSION RUNS)
    if(NOT DEFINED arg_${required} OR "${arg_${required}}" STREQUAL "")
      message(FATAL_ERROR "hoverguard_add_mission_test: ${required} is required")
    endif()
  endforeach()
  if(NOT arg_RUNS MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "hoverguard_add_mission_test(${arg_NAME}): RUNS = '${arg_RUNS}': must be a positive integer")
  endif()
  get_filename_component(mission "${arg_MISSION}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT EXISTS "${mission}" OR IS_DIRECTORY "${mission}")
    message(FATAL_ERROR "hoverguard_add_mission_test(${arg_NAME}): MISSION ${mission}: no such file")
  endif()
  if(NOT TARGET hoverguard::hoverguard)
    message(FATAL_ERROR "hoverguard_add_mission_test: the hoverguard::hoverguard executable is not "
                        "imported (find_package(hoverguard) first)")
  endif()
  set(out "${CMAKE_CURRENT_BINARY_DIR}/hoverguard/${arg_NAME}")
  set(command $<TARGET_FILE:hoverguard::hoverguard> batch "${mission}" --runs ${arg_RUNS}
      --out "${out}" --junit "${out}.junit.xml" --assert-no-collision)
  if(DEFINED arg_LAW)
    list(APPEND command --law ${arg_LAW})
  endif()
  if(DEFINED arg_SEED)
    list(APPEND command --seed ${arg_SEED})
  endif()
  if(DEFINED arg_JOBS)
    list(APPEND command --jobs ${arg_JOBS})
  endif()
  # The batch refuses a non-empty --out: each ctest run starts from an empty directory; the
  # batch's own exit code is the test's (0 pass, 2 bad input, 3 a run collided or failed).
  add_test(NAME ${arg_NAME}
    COMMAND sh -c "rm -rf -- \"$1\" && mkdir -p \"$1\" && shift && exec \"$@\"" sh "${out}" ${command})
endfunction()
