# sensing: lidar (Embree), optical flow, local map (OctoMap), planes (PCL).
# Public headers include Eigen and our own headers only: Embree and PCL are PRIVATE, so targets
# that link hoverguard_sensing never compile their headers.
find_package(embree 3 REQUIRED)  # Debian 12: embree-config.cmake 3.13.5, imported target `embree`
find_package(PCL 1.13 REQUIRED COMPONENTS common io search kdtree segmentation features)
find_package(octomap REQUIRED)  # OCTOMAP_INCLUDE_DIRS, OCTOMAP_LIBRARIES
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Random's ziggurat normal_distribution (lidar.cc)

add_library(hoverguard_sensing
  embree_scene.cc
  sensor_mount.cc
  beam_pattern.cc
  lidar.cc
  optical_flow_sensor.cc
  scan_export.cc
  local_map.cc
  plane_extraction.cc
  plane_tracker.cc
)
target_include_directories(hoverguard_sensing PUBLIC ${HOVERGUARD_ROOT})
target_link_libraries(hoverguard_sensing
  PUBLIC hoverguard_world hoverguard_control Eigen3::Eigen
  PRIVATE embree ${OCTOMAP_LIBRARIES})
# Boost by include directory, not the Boost::headers target: a static library's PRIVATE targets
# reach its consumers' link lines, and other directories do not define Boost::headers.
target_include_directories(hoverguard_sensing SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})

# PCL only in scan_export.cc and plane_extraction.cc. Linked by file so that consumers in other directories need none of
# PCL's imported targets (pcl_io's interface names VTK:: and Boost:: targets defined only here).
# (/usr/include itself is dropped from PCL's list: as -isystem it breaks libstdc++'s #include_next.)
set(hoverguard_pcl_includes ${PCL_COMMON_INCLUDE_DIRS})
list(FILTER hoverguard_pcl_includes EXCLUDE REGEX "^/usr/include/?$")
list(TRANSFORM hoverguard_pcl_includes PREPEND "-isystem")  # PCL's headers warn under -Wpedantic
list(TRANSFORM PCL_DEFINITIONS REPLACE "^-D" "" OUTPUT_VARIABLE hoverguard_pcl_definitions)
set_source_files_properties(scan_export.cc plane_extraction.cc PROPERTIES
  COMPILE_OPTIONS "${hoverguard_pcl_includes}"
  COMPILE_DEFINITIONS "${hoverguard_pcl_definitions}")
target_link_libraries(hoverguard_sensing PRIVATE ${PCL_IO_LIBRARY} ${PCL_SEGMENTATION_LIBRARY} ${PCL_FEATURES_LIBRARY}
  ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY} ${PCL_COMMON_LIBRARY})
