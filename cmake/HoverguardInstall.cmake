# `cmake --install build --prefix P` and `cpack -G DEB`: the libraries, headers, executable,
# bundled data and a CMake package (docs/ARCHITECTURE.md, "Installed package").
#
#   find_package(hoverguard 0.2 REQUIRED COMPONENTS control sensing sim)
#     hoverguard::control  libhoverguard_control.a, Eigen only (embeddable flight code)
#     hoverguard::sensing  the world, lidar, map and planes  } both: libhoverguard.so, one shared
#     hoverguard::sim      missions, batches, Section V      } library holding every other target
#     hoverguard::hoverguard  the executable;  hoverguard_add_mission_test(): HoverguardMissionTest.cmake
#
# Why one shared library: the static targets link Embree, OctoMap, PCL, FCL, assimp, TBB,
# yaml-cpp and PLplot privately; as a shared library those stay its own dependencies (resolved
# by the loader, listed by dpkg-shlibdeps in the .deb) and a downstream project needs none of
# their CMake packages. The executable keeps linking the static targets (no PLT in the loop).
include(GNUInstallDirs)
# `cmake --install` and cpack install what was built, without first rebuilding everything (the
# tests/install check runs inside ctest, after the build).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)
include(CMakePackageConfigHelpers)

set(hoverguard_shared_members
  hoverguard_parameter_checks hoverguard_control hoverguard_world hoverguard_sensing hoverguard_validation hoverguard_vehicle
  hoverguard_output hoverguard_loop hoverguard_faults hoverguard_paper hoverguard_mission hoverguard_mission_io
  hoverguard_batch_support hoverguard_batch hoverguard_report)
foreach(member IN LISTS hoverguard_shared_members)
  if(NOT TARGET ${member})
    message(FATAL_ERROR "HoverguardInstall.cmake: no target ${member} (update the member list)")
  endif()
endforeach()

add_library(hoverguard_shared SHARED ${CMAKE_CURRENT_LIST_DIR}/shared_library_anchor.cc)
set_target_properties(hoverguard_shared PROPERTIES
  OUTPUT_NAME hoverguard
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME shared)
# Every object of the members (--whole-archive; CMake's WHOLE_ARCHIVE feature refuses a target that
# is also linked plainly, as the members link each other), then the members' own dependencies.
set(hoverguard_shared_archives "")
foreach(member IN LISTS hoverguard_shared_members)
  list(APPEND hoverguard_shared_archives "$<TARGET_FILE:${member}>")
endforeach()
target_link_options(hoverguard_shared PRIVATE
  -Wl,--whole-archive ${hoverguard_shared_archives} -Wl,--no-whole-archive)
add_dependencies(hoverguard_shared ${hoverguard_shared_members})
target_link_libraries(hoverguard_shared PRIVATE ${hoverguard_shared_members} INTERFACE Eigen3::Eigen)
target_include_directories(hoverguard_shared INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hoverguard>)

# The components, as the package's users see them.
add_library(hoverguard_sensing_component INTERFACE)
target_link_libraries(hoverguard_sensing_component INTERFACE hoverguard_shared)
set_target_properties(hoverguard_sensing_component PROPERTIES EXPORT_NAME sensing)
add_library(hoverguard_sim_component INTERFACE)
target_link_libraries(hoverguard_sim_component INTERFACE hoverguard_shared)
set_target_properties(hoverguard_sim_component PROPERTIES EXPORT_NAME sim)
foreach(target hoverguard_parameter_checks hoverguard_control)
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
    "$<BUILD_INTERFACE:${HOVERGUARD_ROOT}>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hoverguard>")
endforeach()
set_target_properties(hoverguard_control PROPERTIES EXPORT_NAME control)
set_target_properties(hoverguard_parameter_checks PROPERTIES EXPORT_NAME parameter_checks)
set_target_properties(hoverguard PROPERTIES EXPORT_NAME hoverguard)

# Data the executable finds relative to itself (apps/data_paths.h): <prefix>/share/hoverguard.
set(HOVERGUARD_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/hoverguard)
set(HOVERGUARD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hoverguard)

install(TARGETS hoverguard_parameter_checks hoverguard_control EXPORT hoverguard-control-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hoverguard_shared hoverguard_sensing_component hoverguard_sim_component
  EXPORT hoverguard-sim-targets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hoverguard EXPORT hoverguard-app-targets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT hoverguard-control-targets NAMESPACE hoverguard:: DESTINATION ${HOVERGUARD_CMAKE_DIR})
install(EXPORT hoverguard-sim-targets NAMESPACE hoverguard:: DESTINATION ${HOVERGUARD_CMAKE_DIR})
install(EXPORT hoverguard-app-targets NAMESPACE hoverguard:: DESTINATION ${HOVERGUARD_CMAKE_DIR})

# Headers under include/hoverguard/, by their path from the repository root ("control/pilot.h").
foreach(dir control sensing src)
  install(DIRECTORY ${HOVERGUARD_ROOT}/${dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hoverguard
    FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY ${HOVERGUARD_ROOT}/worlds ${HOVERGUARD_ROOT}/meshes
  DESTINATION ${HOVERGUARD_INSTALL_DATADIR})
install(FILES ${HOVERGUARD_ROOT}/README.md ${HOVERGUARD_ROOT}/docs/ARCHITECTURE.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/hoverguardConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hoverguardConfig.cmake INSTALL_DESTINATION ${HOVERGUARD_CMAKE_DIR})
# 0.x: a minor version is a new interface (0.2 does not satisfy 0.1).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hoverguardConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hoverguardConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/hoverguardConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/HoverguardMissionTest.cmake
  DESTINATION ${HOVERGUARD_CMAKE_DIR})

# The .pc file finds the prefix from its own directory, whatever the libdir's depth
# (lib/x86_64-linux-gnu on Debian with prefix /usr).
file(RELATIVE_PATH HOVERGUARD_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(${CMAKE_CURRENT_LIST_DIR}/hoverguard-control.pc.in
  ${CMAKE_CURRENT_BINARY_DIR}/hoverguard-control.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hoverguard-control.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# cpack -G DEB: dependencies by Debian package name from the binaries (dpkg-shlibdeps), plus
# libeigen3-dev for the headers' users.
set(CPACK_PACKAGE_NAME hoverguard)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "hoverguard developers <hoverguard@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Reactive collision avoidance for teleoperated VTOL aircraft: library and simulator")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.3)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
