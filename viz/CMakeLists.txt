# Pictures: map panels and trajectory plots. A target of its own so that the core
# libraries never link OpenCV's drawing and GUI modules.
add_library(omninav_viz STATIC src/map_picture.cc src/map_panel.cc src/nav_view.cc)
add_library(omninav::viz ALIAS omninav_viz)
target_include_directories(omninav_viz PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omninav_viz PUBLIC omninav::core omninav::io omninav::mapping
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_highgui)
set_target_properties(omninav_viz PROPERTIES EXPORT_NAME viz POSITION_INDEPENDENT_CODE ON)
omninav_set_warnings(omninav_viz)
install(TARGETS omninav_viz EXPORT omninavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
