# A separate project that uses an installed omninav through find_package (run by the
# package_consumer test).
cmake_minimum_required(VERSION 3.25)
project(omninav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(omninav 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE omninav::io omninav::sim)
