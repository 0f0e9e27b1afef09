hoverguard_add_test(hoverguard_cli_test hoverguard_cli_test.cc)
target_compile_definitions(hoverguard_cli_test PRIVATE
  HOVERGUARD_BINARY="$<TARGET_FILE:hoverguard>")
add_dependencies(hoverguard_cli_test hoverguard)
