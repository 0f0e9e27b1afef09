# Seeing a run: the replay recorder (a run observer), the replay document and its
# self-contained HTML page, the batch and sweep report pages and the PNG figures of a run.
# The page's own assets (assets/) and three.js with its OrbitControls (Debian's libjs-three,
# r111, a classic script: inlined as is, no bundler) are compiled in (embed_assets.cmake).
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_file(HOVERGUARD_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
          DOC "three.js r111 (Debian libjs-three)")
find_file(HOVERGUARD_ORBIT_CONTROLS_JS OrbitControls.js
          PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH
          DOC "three.js's OrbitControls (Debian libjs-three)")
if(NOT HOVERGUARD_THREE_JS OR NOT HOVERGUARD_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found in /usr/share/javascript/three: install Debian's "
                      "libjs-three (setup.sh does), or set HOVERGUARD_THREE_JS and "
                      "HOVERGUARD_ORBIT_CONTROLS_JS")
endif()
set(_assets
  "kReplayHtml=${CMAKE_CURRENT_SOURCE_DIR}/assets/replay.html"
  "kReplayCss=${CMAKE_CURRENT_SOURCE_DIR}/assets/replay.css"
  "kReplayJs=${CMAKE_CURRENT_SOURCE_DIR}/assets/replay.js"
  "kReportHtml=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.html"
  "kReportJs=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js"
  "kSweepHtml=${CMAKE_CURRENT_SOURCE_DIR}/assets/sweep.html"
  "kSweepJs=${CMAKE_CURRENT_SOURCE_DIR}/assets/sweep.js"
  "kThreeJs=${HOVERGUARD_THREE_JS}"
  "kOrbitControlsJs=${HOVERGUARD_ORBIT_CONTROLS_JS}")
set(_asset_files)
foreach(entry IN LISTS _assets)
  string(REGEX REPLACE "^[^=]*=" "" file "${entry}")
  list(APPEND _asset_files "${file}")
endforeach()
set(_asset_header "${CMAKE_CURRENT_BINARY_DIR}/generated/src/report/report_assets.h")
string(REPLACE ";" "|" _assets_arg "${_assets}")
add_custom_command(
  OUTPUT "${_asset_header}"
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${_assets_arg}" "-DOUTPUT=${_asset_header}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  DEPENDS ${_asset_files} "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  COMMENT "Embedding the replay and report pages' assets"
  VERBATIM)

add_library(hoverguard_report
  base64.cc
  display_mesh.cc
  replay_recorder.cc
  replay_document.cc
  replay_page.cc
  run_figures.cc
  batch_page.cc
  run_replay.cc
  batch_replays.cc
  journal_replays.cc
  sweep_page.cc
  sweep_replays.cc
  "${_asset_header}"
)
target_include_directories(hoverguard_report PUBLIC ${HOVERGUARD_ROOT}
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
# The embedded three.js is one 850 kB literal: GCC and Clang take it; Clang's -Wpedantic notes
# that the standard only requires 64 kB.
target_compile_options(hoverguard_report PRIVATE -Wno-overlength-strings)
target_link_libraries(hoverguard_report
  PUBLIC hoverguard_mission
  PUBLIC hoverguard_batch
  PRIVATE hoverguard_output hoverguard_mission_io hoverguard_world nlohmann_json::nlohmann_json
    Threads::Threads)
