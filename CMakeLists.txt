cmake_minimum_required(VERSION 3.10)
project(beacon_landing)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Each target's files compile as a few unity units: the ROS, Eigen, OpenCV and gtest headers are
# parsed, and their templates instantiated, once per unit instead of once per file (a clean
# Release build: 810 -> 566 CPU-s; the sanitizer build likewise). File-local names therefore must
# not clash within a target. -DBEACON_LANDING_UNITY_BUILD=OFF compiles file by file (quicker
# incremental rebuilds while editing; it also shows an include a file forgot).
option(BEACON_LANDING_UNITY_BUILD "Compile each target as unity units" ON)
set(CMAKE_UNITY_BUILD ${BEACON_LANDING_UNITY_BUILD})
# Our own code is warning-free; ROS and OpenCV headers come in as SYSTEM includes below.
set(BEACON_LANDING_WARNINGS -Wall -Wextra -Wpedantic -Werror)

find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib std_msgs sensor_msgs geometry_msgs nav_msgs visualization_msgs
  diagnostic_msgs image_transport cv_bridge tf2 tf2_ros tf2_eigen tf2_geometry_msgs
  diagnostic_updater dynamic_reconfigure rosbag message_generation)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(yaml-cpp REQUIRED)

add_message_files(FILES BeaconDetection.msg BeaconDetections.msg EstimatorStatus.msg ApproachGuidance.msg)
generate_messages(DEPENDENCIES std_msgs)
# Run-time tunables (the .cfg's shebang needs Debian's python3 first on PATH).
generate_dynamic_reconfigure_options(cfg/LandingEstimator.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES beacon_landing_core beacon_landing_params beacon_landing_sim beacon_landing_eval beacon_landing_ros
  CATKIN_DEPENDS roscpp nodelet std_msgs sensor_msgs geometry_msgs nav_msgs visualization_msgs
    image_transport cv_bridge tf2 tf2_ros diagnostic_updater dynamic_reconfigure rosbag message_runtime
  DEPENDS EIGEN3 OpenCV)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS})

# One file per layer, in dependency order: core (Eigen + OpenCV only), parameter files,
# simulator, scorer, ROS layer, tools, tests and benchmarks (not in `all`).
include(cmake/core.cmake)
include(cmake/params.cmake)
include(cmake/sim.cmake)
include(cmake/eval.cmake)
include(cmake/ros.cmake)
include(cmake/tests.cmake)
include(cmake/bench.cmake)
