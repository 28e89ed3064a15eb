find_package(GTest REQUIRED)
include(GoogleTest)

add_library(omninav_test_helpers STATIC helpers/test_helpers.cc)
target_include_directories(omninav_test_helpers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(omninav_test_helpers PUBLIC omninav::core omninav::io omninav::sim
  GTest::gtest)
target_compile_definitions(omninav_test_helpers PUBLIC
  OMNINAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OMNINAV_BINARY="$<TARGET_FILE:omninav>")
omninav_set_warnings(omninav_test_helpers)

# omninav_add_test(<module>/<name> [LIBS ...]): tests/<module>/<name>.cc, one executable.
function(omninav_add_test path)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.cc)
  target_link_libraries(${name} PRIVATE omninav_test_helpers ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  omninav_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

omninav_add_test(core/pose2_test)
omninav_add_test(core/trajectory_metrics_test)
omninav_add_test(io/config_io_test)
omninav_add_test(io/sensor_config_io_test)
omninav_add_test(io/log_io_test LIBS opencv_core opencv_imgcodecs)
omninav_add_test(io/carmen_reader_test LIBS ZLIB::ZLIB)
omninav_add_test(io/log_clock_test LIBS omninav::egomotion)
omninav_add_test(io/map_server_test LIBS opencv_core opencv_imgcodecs)
omninav_add_test(io/atomic_output_test)
if(OMNINAV_WITH_ROS)
  omninav_add_test(io/bag_test LIBS omninav_ros_bag)
  target_include_directories(bag_test PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
endif()
omninav_add_test(sim/world_io_test)
omninav_add_test(sim/ray_caster_test)
omninav_add_test(sim/truth_map_test)
omninav_add_test(sim/sensor_simulators_test)
omninav_add_test(sim/simulate_test)
omninav_add_test(stereo/omni_stereo_model_test LIBS omninav::stereo omninav::sim)
omninav_add_test(stereo/panorama_matcher_test LIBS omninav::stereo omninav::sim)
omninav_add_test(apps/cli_test LIBS opencv_core opencv_imgcodecs)
omninav_add_test(apps/build_test LIBS octomap octomath pcl_io pcl_common opencv_core opencv_imgcodecs
  nlohmann_json::nlohmann_json)
add_dependencies(build_test omninav)
omninav_add_test(apps/navigate_cli_test LIBS omninav::io opencv_core opencv_imgcodecs opencv_videoio
  nlohmann_json::nlohmann_json)
add_dependencies(navigate_cli_test omninav)
omninav_add_test(apps/interrupt_test LIBS omninav::io nlohmann_json::nlohmann_json)
add_dependencies(interrupt_test omninav)
add_dependencies(cli_test omninav)

# Another CMake project can find_package(omninav) from an installed tree. (Not in the
# sanitizer build: the consumer would need the sanitizer runtime; packaging is no memory test.)
if(NOT OMNINAV_SANITIZE)
  add_test(NAME package_consumer
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_consumer PROPERTIES TIMEOUT 300)
endif()

omninav_add_test(mapping/occupancy_test LIBS omninav::mapping)
omninav_add_test(mapping/grid_test LIBS omninav::mapping)
omninav_add_test(mapping/height_tree_test LIBS omninav::mapping)
omninav_add_test(mapping/map_builder_test LIBS omninav::mapping)
omninav_add_test(mapping/rules_test LIBS omninav::mapping)
omninav_add_test(mapping/sensor_health_test LIBS omninav::mapping)
omninav_add_test(mapping/scenario_test LIBS omninav::mapping)
omninav_add_test(mapping/mover_tracker_test LIBS omninav::mapping omninav::sim)
omninav_add_test(pipeline/stereo_images_test LIBS omninav::pipeline)
omninav_add_test(pipeline/object_accuracy_test LIBS omninav::pipeline)
omninav_add_test(mapping/map_export_test LIBS omninav::mapping omninav::viz pcl_io opencv_core opencv_imgcodecs)
omninav_add_test(egomotion/point_alignment_test LIBS omninav::egomotion)
omninav_add_test(egomotion/evaluation_test LIBS omninav::egomotion)
omninav_add_test(egomotion/line_features_test LIBS omninav::egomotion)
omninav_add_test(egomotion/correlative_test LIBS omninav::egomotion)
omninav_add_test(egomotion/tracker_test LIBS omninav::egomotion omninav::sim omninav::nav)
omninav_add_test(egomotion/pose_graph_test LIBS omninav::egomotion omninav::sim)
omninav_add_test(planning/two_arc_planner_test LIBS omninav::planning)
omninav_add_test(nav/navigate_test LIBS omninav::nav)

# The soak program (bench/soak.cc), short: in window mode the resident memory must stay
# flat after a minute's warm-up; in the sanitizer build LeakSanitizer checks it at exit
# (ASan's own bookkeeping makes the memory figure meaningless there).
add_executable(soak_test ${PROJECT_SOURCE_DIR}/bench/soak.cc)
target_link_libraries(soak_test PRIVATE omninav::nav)
omninav_set_warnings(soak_test)
if(OMNINAV_SANITIZE)
  add_test(NAME soak_short COMMAND soak_test --minutes 2 --warmup 1)
else()
  add_test(NAME soak_short COMMAND soak_test --minutes 3 --warmup 1 --max-growth-mb 8)
endif()

if(OMNINAV_WITH_ROS)
  # The closed loop over a real roscore (started by the test on a free port): one process
  # owns it, so the binary is one ctest test, run alone (it paces the simulation to the
  # wall clock, or to half of it under the sanitizers).
  add_executable(closed_loop_test rosnode/closed_loop_test.cc)
  target_link_libraries(closed_loop_test PRIVATE omninav_test_helpers omninav_rosnode omninav_ros_node
    omninav::sim opencv_core opencv_imgcodecs GTest::gtest)
  # The simulation runs at half the wall clock's pace under the sanitizers (see the test).
  if(OMNINAV_SANITIZE)
    set(omninav_sim_rate 0.5)
  else()
    set(omninav_sim_rate 1.0)
  endif()
  target_compile_definitions(closed_loop_test PRIVATE
    OMNINAV_NODE="$<TARGET_FILE:omninav_node>" OMNINAV_SIM_NODE="$<TARGET_FILE:omninav_sim_node>"
    OMNINAV_SIM_RATE=${omninav_sim_rate})
  omninav_set_warnings(closed_loop_test)
  add_dependencies(closed_loop_test omninav_node omninav_sim_node)
  add_test(NAME ClosedLoopTest COMMAND closed_loop_test)
  set_tests_properties(ClosedLoopTest PROPERTIES RUN_SERIAL TRUE TIMEOUT 900
    ENVIRONMENT "PATH=/usr/bin:$ENV{PATH}")
endif()
