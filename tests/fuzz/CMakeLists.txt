# Fuzz harnesses (README.md here). Each harness <name>_fuzz.cc defines LLVMFuzzerTestOneInput;
# every build makes <name>_replay (the harness + replay_main.cc) and the ctest
# fuzz_replay_<name>, which runs the stored corpus and the regressions once; with
# HOVERGUARD_FUZZ=ON (Clang, cmake/Fuzzing.cmake) also <name>_fuzz, the libFuzzer binary.
find_package(spdlog REQUIRED)

function(hoverguard_add_fuzz_harness name)
  set(libraries ${ARGN} spdlog::spdlog)
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_executable(${name}_replay ${name}_fuzz.cc replay_main.cc)
  target_link_libraries(${name}_replay PRIVATE ${libraries})
  target_compile_definitions(${name}_replay PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
  add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${dirs})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz_replay TIMEOUT 600)
  if(HOVERGUARD_FUZZ)
    add_executable(${name}_fuzz ${name}_fuzz.cc)
    target_link_libraries(${name}_fuzz PRIVATE ${libraries})
    target_compile_definitions(${name}_fuzz PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

hoverguard_add_fuzz_harness(world_loader hoverguard_world)
hoverguard_add_fuzz_harness(mission_loader hoverguard_mission_io)
hoverguard_add_fuzz_harness(mesh_import hoverguard_world)
hoverguard_add_fuzz_harness(stick_profile hoverguard_mission_io)
hoverguard_add_fuzz_harness(batch_journal hoverguard_batch)
