# The closed loop and its seams (docs/ARCHITECTURE.md, "one loop, three seams"): the loop's
# state, the Perception, RunObserver and RunJudge interfaces, the stick source. Control and
# vehicle only: the implementations of the seams live beside what they wrap.
add_library(hoverguard_loop
  closed_loop.cc
)
target_include_directories(hoverguard_loop PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_loop PUBLIC hoverguard_control hoverguard_vehicle)
