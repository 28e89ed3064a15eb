omninav_add_library(core
  SOURCES core/pose2.cc core/errors.cc core/trajectory.cc core/trajectory_metrics.cc
    core/enum_names.cc
  PUBLIC_DEPS Eigen3::Eigen)

if(OMNINAV_WITH_ROS)
  set(OMNINAV_IO_BAG_SOURCES io/bag_reader.cc io/bag_writer.cc io/bag_messages.cc)
  set(OMNINAV_IO_BAG_DEPS omninav_ros_bag)
else()
  set(OMNINAV_IO_BAG_SOURCES io/bag_none.cc)
  set(OMNINAV_IO_BAG_DEPS)
endif()
omninav_add_library(io
  SOURCES io/yaml_reader.cc io/line_reader.cc io/tokenize.cc io/config_io.cc io/sensor_config_io.cc io/disparity_png.cc
          io/log_reader.cc io/log_writer.cc io/carmen_reader.cc io/record_source.cc
          io/atomic_output.cc io/map_server.cc io/log_summary.cc io/tum.cc io/live_input.cc io/record_clock.cc io/convert.cc
          ${OMNINAV_IO_BAG_SOURCES}
  PUBLIC_DEPS omninav::core
  PRIVATE_DEPS yaml-cpp opencv_core opencv_imgcodecs ZLIB::ZLIB ${OMNINAV_IO_BAG_DEPS})

omninav_add_library(stereo
  SOURCES stereo/omni_stereo_model.cc stereo/disparity_cloud.cc stereo/panorama_matcher.cc
  PUBLIC_DEPS omninav::core pcl_common opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_calib3d)

omninav_add_library(sim
  SOURCES sim/world.cc sim/world_io.cc sim/ray_caster.cc sim/lrf_simulator.cc
          sim/stereo_simulator.cc sim/odometry_simulator.cc sim/path_follower.cc
          sim/truth_map.cc sim/simulate.cc sim/panorama_renderer.cc
  PUBLIC_DEPS omninav::core omninav::io omninav::stereo opencv_core
  PRIVATE_DEPS yaml-cpp)

omninav_add_library(egomotion
  SOURCES egomotion/point_alignment.cc egomotion/scan_features.cc egomotion/icp.cc
          egomotion/line_features.cc egomotion/correlative.cc egomotion/estimator.cc
          egomotion/evaluation.cc egomotion/tracker.cc egomotion/local_map.cc
          egomotion/pose_graph.cc egomotion/log_tracker.cc
  PUBLIC_DEPS omninav::core omninav::io
  PRIVATE_DEPS pcl_common pcl_registration pcl_kdtree pcl_search Ceres::ceres)
# GCC 12 reports a false -Warray-bounds inside Eigen's SSE code as PCL's ICP instantiates it.
set_source_files_properties(egomotion/icp.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)

omninav_add_library(mapping
  SOURCES mapping/occupancy.cc mapping/stereo_columns.cc mapping/occupancy_map.cc
          mapping/column_layout.cc mapping/stereo_inserter.cc mapping/lrf_inserter.cc
          mapping/log_mapper.cc mapping/map_evaluation.cc mapping/map_export.cc
          mapping/sensor_health.cc mapping/height_tree.cc mapping/mover_tracker.cc
  PUBLIC_DEPS omninav::core omninav::io omninav::stereo octomap octomath
  PRIVATE_DEPS pcl_io opencv_core opencv_imgcodecs)

omninav_add_library(planning
  SOURCES planning/clearance_map.cc planning/route_field.cc planning/two_arc_planner.cc
  PUBLIC_DEPS omninav::core)

omninav_add_library(nav
  SOURCES nav/navigate.cc nav/navigator.cc
  PUBLIC_DEPS omninav::core omninav::sim omninav::mapping omninav::egomotion omninav::planning)

if(OMNINAV_WITH_ROS)
  # The ROS 1 nodes (rosnode/nodes.h); they share the bag's message conversions (io).
  add_library(omninav_rosnode STATIC rosnode/navigation_node.cc rosnode/sim_node.cc
    rosnode/node_setup.cc rosnode/ros_master.cc)
  target_include_directories(omninav_rosnode PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
  target_link_libraries(omninav_rosnode PRIVATE omninav::nav omninav::sim omninav::io
    omninav::mapping pcl_common omninav_ros_node)
  omninav_set_warnings(omninav_rosnode)
endif()
