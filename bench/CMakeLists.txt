find_package(benchmark REQUIRED)

# omninav_add_bench(<name> LIBS ... [SOURCE_DIR]): bench/<name>.cc, one executable;
# SOURCE_DIR defines OMNINAV_SOURCE_DIR for programs that read the bundled data.
function(omninav_add_bench name)
  cmake_parse_arguments(B "SOURCE_DIR" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${B_LIBS})
  if(B_SOURCE_DIR)
    target_compile_definitions(${name} PRIVATE OMNINAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  omninav_set_warnings(${name})
endfunction()

omninav_add_bench(bench_simulator LIBS omninav::sim benchmark::benchmark SOURCE_DIR)
omninav_add_bench(map_accuracy LIBS omninav::mapping omninav::io omninav::viz)
omninav_add_bench(bench_map_update LIBS omninav::mapping omninav::sim SOURCE_DIR)
omninav_add_bench(egomotion_points LIBS omninav::egomotion omninav::io)
omninav_add_bench(bench_egomotion LIBS omninav::egomotion omninav::io SOURCE_DIR)
omninav_add_bench(navigate_eval LIBS omninav::nav omninav::io)
omninav_add_bench(soak LIBS omninav::nav)
omninav_add_bench(octree_accuracy LIBS omninav::mapping omninav::sim omninav::io SOURCE_DIR)
if(OMNINAV_WITH_ROS)
  omninav_add_bench(ros_latency LIBS omninav_rosnode omninav_ros_node omninav::nav omninav::sim
    omninav::io SOURCE_DIR)
  target_include_directories(ros_latency PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
  target_compile_definitions(ros_latency PRIVATE OMNINAV_NODE="$<TARGET_FILE:omninav_node>")
  add_dependencies(ros_latency omninav_node)
endif()
