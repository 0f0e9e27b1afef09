# The installed package, the examples built against it, and the .deb (install_test.sh).
add_test(NAME install_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${HOVERGUARD_ROOT})
set_tests_properties(install_package PROPERTIES TIMEOUT 900 LABELS install)
