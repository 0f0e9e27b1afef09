# HOVERGUARD_SANITIZE=ON: every target of the project built with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC or Clang), for the whole test suite in its own build folder:
#   cmake -S . -B build-asan -DHOVERGUARD_SANITIZE=ON && cmake --build build-asan -j2
#   ctest --test-dir build-asan -LE 'install|slurm' -j2
# Any UB report aborts the test (-fno-sanitize-recover). The Debian libraries (Embree, TBB,
# OctoMap, PCL, assimp, yaml-cpp, ...) are not instrumented: their own memory errors are not
# seen, only their calls into ours. tests/sanitizers/ holds the suppressions (each with its
# reason) and says which tests are left out; .ci/run sets the run-time options.
option(HOVERGUARD_SANITIZE "Build everything with ASan + UBSan (a separate build folder)" OFF)
if(HOVERGUARD_SANITIZE)
  set(HOVERGUARD_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
  add_compile_options(${HOVERGUARD_SANITIZER_FLAGS} -g1)
  add_link_options(${HOVERGUARD_SANITIZER_FLAGS})
endif()
