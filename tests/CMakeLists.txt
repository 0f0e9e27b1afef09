find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

# hoverguard_add_test(<name> <source> <libraries...>): one gtest executable per module file.
function(hoverguard_add_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(control)
add_subdirectory(vehicle)
add_subdirectory(output)
add_subdirectory(world)
add_subdirectory(validation)
add_subdirectory(sensing)
add_subdirectory(paper)
add_subdirectory(mission)
add_subdirectory(loop)
add_subdirectory(faults)
add_subdirectory(batch)
add_subdirectory(report)
add_subdirectory(apps)
add_subdirectory(verdicts)
add_subdirectory(benchmarks)
add_subdirectory(install)
add_subdirectory(slurm)
add_subdirectory(fuzz)

# setup.sh refuses an argument it does not know, with exit 2, before installing or building anything.
add_test(NAME setup_sh_refuses_unknown_argument
  COMMAND bash -c "out=$(\"$0\" --bogus 2>&1); rc=$?; echo \"$out (exit $rc)\"; [ $rc -eq 2 ] && [[ $out == *\"unknown argument '--bogus'\"* ]]"
          ${HOVERGUARD_ROOT}/setup.sh)
