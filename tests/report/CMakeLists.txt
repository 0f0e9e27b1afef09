# Seeing a run (src/report/): the recorder, the document, the pages, and the pages in Chromium.
hoverguard_add_test(replay_recorder_test replay_recorder_test.cc hoverguard_report)
hoverguard_add_test(replay_document_test replay_document_test.cc hoverguard_report nlohmann_json::nlohmann_json)
hoverguard_add_test(replay_page_test replay_page_test.cc hoverguard_report)
hoverguard_add_test(sweep_page_test sweep_page_test.cc hoverguard_report nlohmann_json::nlohmann_json)
find_program(HOVERGUARD_CHROMIUM NAMES chromium chromium-browser DOC "headless browser for tests/report")
if(NOT HOVERGUARD_CHROMIUM)
  set(HOVERGUARD_CHROMIUM "")
  message(STATUS "chromium not found: the replay pages' browser tests will be skipped")
endif()
hoverguard_add_test(replay_browser_test replay_browser_test.cc hoverguard_report nlohmann_json::nlohmann_json)
target_compile_definitions(replay_browser_test PRIVATE HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>"
  HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}" HOVERGUARD_CHROMIUM="${HOVERGUARD_CHROMIUM}")
add_dependencies(replay_browser_test hoverguard)
