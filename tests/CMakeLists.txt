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
add_subdirectory(paper)
add_subdirectory(apps)
add_subdirectory(benchmarks)
