# HOVERGUARD_FUZZ=ON: the libFuzzer harnesses of tests/fuzz/ (<name>_fuzz), with every project
# target instrumented for coverage, ASan and UBSan. Needs Clang (Debian's clang-16 and
# libclang-rt-16-dev), in its own build folder:
#   CC=clang-16 CXX=clang++-16 cmake -S . -B build-fuzz -DHOVERGUARD_FUZZ=ON
#   cmake --build build-fuzz -j2 --target world_loader_fuzz ...
# With HOVERGUARD_SANITIZE=ON as well (what .ci/run does), one build folder holds both the
# sanitized test suite and the fuzzers: the libraries are compiled once.
# Without it tests/fuzz/ still builds each harness into <name>_replay, a plain executable that
# replays the stored corpus and regressions as a ctest (tests/fuzz/README.md).
option(HOVERGUARD_FUZZ "Build the libFuzzer harnesses (Clang only; a separate build folder)" OFF)
if(HOVERGUARD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HOVERGUARD_FUZZ needs Clang: CC=clang-16 CXX=clang++-16 cmake ...")
  endif()
  if(HOVERGUARD_SANITIZE)  # cmake/Sanitizers.cmake gave ASan + UBSan: add the coverage only
    add_compile_options(-fsanitize=fuzzer-no-link)
  else()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer -gline-tables-only)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()
