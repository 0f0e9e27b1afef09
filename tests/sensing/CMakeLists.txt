# tests for sensing
hoverguard_add_test(embree_scene_test embree_scene_test.cc hoverguard_sensing)
hoverguard_add_test(sensor_mount_test sensor_mount_test.cc hoverguard_sensing)
hoverguard_add_test(beam_pattern_test beam_pattern_test.cc hoverguard_sensing)
hoverguard_add_test(lidar_test lidar_test.cc hoverguard_sensing)
hoverguard_add_test(optical_flow_sensor_test optical_flow_sensor_test.cc hoverguard_sensing)
hoverguard_add_test(plane_extraction_test plane_extraction_test.cc hoverguard_sensing)
hoverguard_add_test(plane_tracker_test plane_tracker_test.cc hoverguard_sensing)

# The export test reads the files back with PCL's own readers, so it compiles PCL headers too.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
hoverguard_add_test(scan_export_test scan_export_test.cc hoverguard_sensing
                    ${PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARY})
set(hoverguard_pcl_includes ${PCL_COMMON_INCLUDE_DIRS})
list(FILTER hoverguard_pcl_includes EXCLUDE REGEX "^/usr/include/?$")
list(TRANSFORM PCL_DEFINITIONS REPLACE "^-D" "" OUTPUT_VARIABLE hoverguard_pcl_definitions)
target_include_directories(scan_export_test SYSTEM PRIVATE ${hoverguard_pcl_includes})
target_compile_definitions(scan_export_test PRIVATE ${hoverguard_pcl_definitions})

# The local-map test reads the written .bt back with OctoMap itself.
find_package(octomap REQUIRED)
hoverguard_add_test(local_map_test local_map_test.cc hoverguard_sensing ${OCTOMAP_LIBRARIES})
target_include_directories(local_map_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# End to end against FCL's ground truth, on the bundled worlds.
hoverguard_add_test(sensing_pipeline_test sensing_pipeline_test.cc hoverguard_sensing hoverguard_validation)
target_compile_definitions(sensing_pipeline_test PRIVATE HOVERGUARD_SOURCE_DIR="${HOVERGUARD_ROOT}")

# LidarPerception (lidar, map, planes, tracker) far from the origin.
hoverguard_add_test(lidar_perception_far_test lidar_perception_far_test.cc hoverguard_mission)
