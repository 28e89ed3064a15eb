find_package(benchmark REQUIRED)

add_executable(bench_simulator bench_simulator.cc)
target_link_libraries(bench_simulator PRIVATE omninav::sim benchmark::benchmark)
target_compile_definitions(bench_simulator PRIVATE OMNINAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omninav_set_warnings(bench_simulator)

add_executable(map_accuracy map_accuracy.cc)
target_link_libraries(map_accuracy PRIVATE omninav::mapping omninav::io omninav::viz)
omninav_set_warnings(map_accuracy)

add_executable(bench_map_update bench_map_update.cc)
target_link_libraries(bench_map_update PRIVATE omninav::mapping omninav::sim)
target_compile_definitions(bench_map_update PRIVATE OMNINAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omninav_set_warnings(bench_map_update)

add_executable(egomotion_points egomotion_points.cc)
target_link_libraries(egomotion_points PRIVATE omninav::egomotion omninav::io)
omninav_set_warnings(egomotion_points)

add_executable(bench_egomotion bench_egomotion.cc)
target_link_libraries(bench_egomotion PRIVATE omninav::egomotion omninav::io)
target_compile_definitions(bench_egomotion PRIVATE OMNINAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omninav_set_warnings(bench_egomotion)

add_executable(navigate_eval navigate_eval.cc)
target_link_libraries(navigate_eval PRIVATE omninav::nav omninav::io)
omninav_set_warnings(navigate_eval)

add_executable(soak soak.cc)
target_link_libraries(soak PRIVATE omninav::nav)
omninav_set_warnings(soak)
