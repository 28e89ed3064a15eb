add_executable(omninav omninav_main.cc)
target_link_libraries(omninav PRIVATE omninav::core omninav::io omninav::sim omninav::viz omninav::egomotion CLI11::CLI11)
omninav_set_warnings(omninav)
install(TARGETS omninav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
