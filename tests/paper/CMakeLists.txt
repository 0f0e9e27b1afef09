foreach(name wall_simulation phase_analysis paper_simulations paper_report)
  hoverguard_add_test(${name}_test ${name}_test.cc hoverguard_paper)
endforeach()
target_link_libraries(paper_report_test PRIVATE nlohmann_json::nlohmann_json)
