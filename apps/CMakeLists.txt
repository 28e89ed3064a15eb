# The pipelines behind the subcommands (simulate, egomotion, build, navigate): not installed,
# the CLI is their user.
add_library(omninav_pipeline STATIC ${PROJECT_SOURCE_DIR}/src/pipeline/build.cc
  ${PROJECT_SOURCE_DIR}/src/pipeline/navigate.cc ${PROJECT_SOURCE_DIR}/src/pipeline/log_input.cc
  ${PROJECT_SOURCE_DIR}/src/pipeline/egomotion.cc ${PROJECT_SOURCE_DIR}/src/pipeline/simulate.cc
  ${PROJECT_SOURCE_DIR}/src/pipeline/object_accuracy.cc)
add_library(omninav::pipeline ALIAS omninav_pipeline)
target_include_directories(omninav_pipeline PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(omninav_pipeline PUBLIC omninav::mapping omninav::egomotion omninav::io
  omninav::nav omninav::stereo omninav::sim
  PRIVATE omninav::viz nlohmann_json::nlohmann_json)
omninav_set_warnings(omninav_pipeline)

add_executable(omninav omninav_main.cc)
target_link_libraries(omninav PRIVATE omninav::core omninav::io omninav::sim omninav::viz
  omninav::egomotion omninav::pipeline omninav::nav CLI11::CLI11)
omninav_set_warnings(omninav)
install(TARGETS omninav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(OMNINAV_WITH_ROS)
  foreach(node omninav_node omninav_sim_node)
    add_executable(${node} ${node}.cc)
    target_link_libraries(${node} PRIVATE omninav_rosnode)
    omninav_set_warnings(${node})
    install(TARGETS ${node} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endforeach()
endif()
