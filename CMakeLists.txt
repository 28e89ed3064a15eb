cmake_minimum_required(VERSION 3.25)
project(omninav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OMNINAV_BUILD_TESTS "Build the unit tests" ON)
option(OMNINAV_BUILD_BENCH "Build the benchmarks" ON)
option(OMNINAV_WERROR "Treat compiler warnings as errors" ON)
option(OMNINAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OMNINAV_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz)" OFF)
if(OMNINAV_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OMNINAV_SANITIZE)
  # Every target, tests included: a report stops the test that triggered it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings are set in one place, for every target of the project.
function(omninav_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(OMNINAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui calib3d)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)  # the offline pose graph (egomotion::PoseGraph)
# Debian 12's VTK config fails on a missing MPI target; omninav uses no PCL visualization.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.12 REQUIRED COMPONENTS common io registration kdtree search)

# ROS 1 from Debian 12 (catkin-built packages with CMake configs under /usr): bags through
# rosbag_storage (no roscore needed) and the message types. Their configs run Python
# helpers that need Debian's /usr/bin/python3 (scripts/build puts /usr/bin first in PATH).
option(OMNINAV_WITH_ROS "ROS 1 bags (and nodes): Debian 12's ROS 1 packages" ON)
# omninav_ros_target(name pkg ...): an interface target with the catkin packages' include
# directories and libraries.
function(omninav_ros_target name)
  foreach(pkg ${ARGN})
    find_package(${pkg} REQUIRED)
    list(APPEND dirs ${${pkg}_INCLUDE_DIRS})
    list(APPEND libs ${${pkg}_LIBRARIES})
  endforeach()
  add_library(${name} INTERFACE)
  target_include_directories(${name} SYSTEM INTERFACE ${dirs})
  target_link_libraries(${name} INTERFACE ${libs})
endfunction()
if(OMNINAV_WITH_ROS)
  omninav_ros_target(omninav_ros_bag rosbag_storage roscpp_serialization rostime sensor_msgs
                     stereo_msgs nav_msgs geometry_msgs tf2_msgs)
  install(TARGETS omninav_ros_bag EXPORT omninavTargets)
  # The nodes: roscpp and the messages they add.
  omninav_ros_target(omninav_ros_node roscpp std_msgs rosgraph_msgs pcl_conversions)
  target_link_libraries(omninav_ros_node INTERFACE omninav_ros_bag)
endif()

# omninav_add_library(name SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One target per module: headers in include/omninav/<module>/, sources in src/<module>/.
function(omninav_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(omninav_${name} STATIC ${ARG_SOURCES})  # static, whatever BUILD_SHARED_LIBS says
  add_library(omninav::${name} ALIAS omninav_${name})
  target_include_directories(omninav_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(omninav_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(omninav_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(omninav_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  omninav_set_warnings(omninav_${name})
  install(TARGETS omninav_${name} EXPORT omninavTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

add_subdirectory(src)
add_subdirectory(viz)
add_subdirectory(apps)

install(DIRECTORY include/omninav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY viz/include/omninav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/config data/worlds DESTINATION ${CMAKE_INSTALL_DATADIR}/omninav)
install(EXPORT omninavTargets NAMESPACE omninav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omninav)
configure_package_config_file(src/cmake/omninav-config.cmake.in
  ${PROJECT_BINARY_DIR}/omninav-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omninav)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/omninav-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/omninav-config.cmake
  ${PROJECT_BINARY_DIR}/omninav-config-version.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omninav)

if(OMNINAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMNINAV_FUZZ)
  add_subdirectory(fuzz)
endif()
if(OMNINAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
