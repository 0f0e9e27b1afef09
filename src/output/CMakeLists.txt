# Output writers. PLplot stays private to this target.
#
# PLplot is found through pkg-config, not find_package(plplot): Debian's plplotConfig.cmake
# includes the export files of every binding (tcl, tk, ...), and configuring fails when those
# packages are not installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

add_library(hoverguard_output
  csv_writer.cc
  figure_writer.cc
  atomic_file.cc
  job_directory.cc
)
target_include_directories(hoverguard_output PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_output PRIVATE PkgConfig::PLPLOT)
