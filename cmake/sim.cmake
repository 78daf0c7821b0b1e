# The simulator: a ROS-free library (scenario, trajectories, IR camera, sensors, event stream)
# and two thin ROS front ends that differ only in where the events go (bag or live topics).
add_library(beacon_landing_sim
  src/sim/scenario.cpp
  src/sim/trajectory.cpp
  src/sim/approach_generator.cpp
  src/sim/recorded_approach.cpp
  src/sim/ground_texture.cpp
  src/sim/ir_renderer.cpp
  src/sim/sensors.cpp
  src/sim/estimator_params.cpp
  src/sim/simulation_run.cpp
  src/sim/core_samples.cpp
  src/sim/closed_loop_exposure.cpp)
target_compile_options(beacon_landing_sim PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(beacon_landing_sim beacon_landing_core ${OpenCV_LIBS} ${YAML_CPP_LIBRARIES} yaml-cpp)
install(TARGETS beacon_landing_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_beacon_landing_sim
    test/sim/test_scenario.cpp
    test/sim/test_trajectory.cpp
    test/sim/test_sensors.cpp
    test/sim/test_renderer.cpp)
  if(TARGET test_beacon_landing_sim)
    target_compile_options(test_beacon_landing_sim PRIVATE ${BEACON_LANDING_WARNINGS})
    target_compile_definitions(test_beacon_landing_sim PRIVATE BEACON_LANDING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(test_beacon_landing_sim beacon_landing_sim gtest_main)
  endif()
endif()

# The ROS side: message conversions shared by the bag writer and the live node.
add_library(beacon_landing_sim_ros STATIC src/sim/ros_messages.cpp)
set_target_properties(beacon_landing_sim_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(beacon_landing_sim_ros PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(beacon_landing_sim_ros beacon_landing_sim ${catkin_LIBRARIES})
add_dependencies(beacon_landing_sim_ros ${catkin_EXPORTED_TARGETS})

add_executable(landing_sim_bag src/tools/landing_sim_bag.cpp)
target_compile_options(landing_sim_bag PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(landing_sim_bag beacon_landing_sim_ros beacon_landing_sim beacon_landing_params ${catkin_LIBRARIES})

add_executable(landing_sim_node src/tools/landing_sim_node.cpp)
target_compile_options(landing_sim_node PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(landing_sim_node beacon_landing_sim_ros beacon_landing_sim ${catkin_LIBRARIES})

install(TARGETS landing_sim_bag landing_sim_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config/scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(DIRECTORY data/real_landings DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/data)

if(CATKIN_ENABLE_TESTING)
  # A test that flies a scenario from config/scenarios through the estimator in closed loop.
  function(beacon_landing_add_closed_loop_test target source)
    catkin_add_gtest(${target} ${source} TIMEOUT 120)
    if(TARGET ${target})
      target_compile_options(${target} PRIVATE ${BEACON_LANDING_WARNINGS})
      target_compile_definitions(${target} PRIVATE BEACON_LANDING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      target_link_libraries(${target} beacon_landing_sim beacon_landing_params gtest_main)
    endif()
  endfunction()
  # Exposure control in closed loop (three 1500 m approaches at 10 Hz).
  beacon_landing_add_closed_loop_test(test_exposure_closed_loop test/sim/test_exposure_closed_loop.cpp)
  # Acquisition from 1000 m on the default approach within issue 4's five seconds.
  beacon_landing_add_closed_loop_test(test_acquisition test/sim/test_acquisition.cpp)
endif()
