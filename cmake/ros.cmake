# The ROS layer: message adapters + pipeline + ROS glue (beacon_landing_ros, exported), the
# nodelet plugin and the standalone node.
add_library(beacon_landing_ros
  src/ros/message_adapters.cpp
  src/ros/estimator_pipeline.cpp
  src/ros/node_handle_parameter_reader.cpp
  src/ros/output_messages.cpp
  src/ros/input_diagnostics.cpp
  src/ros/vision_pose_bridge.cpp
  src/ros/estimator_reconfigure.cpp
  src/ros/landing_estimator_ros.cpp)
target_compile_options(beacon_landing_ros PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(beacon_landing_ros beacon_landing_params beacon_landing_core
  ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(beacon_landing_ros ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp
  ${PROJECT_NAME}_gencfg)

add_library(beacon_landing_nodelets src/nodelets/landing_estimator_nodelet.cpp)
target_compile_options(beacon_landing_nodelets PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(beacon_landing_nodelets beacon_landing_ros ${catkin_LIBRARIES})
add_dependencies(beacon_landing_nodelets ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)

add_executable(landing_estimator_node src/tools/landing_estimator_node.cpp)
target_compile_options(landing_estimator_node PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(landing_estimator_node beacon_landing_ros ${catkin_LIBRARIES})
add_dependencies(landing_estimator_node ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)

# The autopilot bridge (launch/mavros_bridge.launch).
add_executable(vision_pose_bridge src/tools/vision_pose_bridge_node.cpp)
target_compile_options(vision_pose_bridge PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(vision_pose_bridge beacon_landing_ros ${catkin_LIBRARIES})
add_dependencies(vision_pose_bridge ${catkin_EXPORTED_TARGETS})

install(TARGETS beacon_landing_ros beacon_landing_nodelets landing_estimator_node vision_pose_bridge
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES launch/landing_estimator.launch launch/mavros_bridge.launch launch/demo.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)
install(FILES config/landing_estimator.yaml config/landing.rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_message_adapters test/ros/test_message_adapters.cpp)
  if(TARGET test_message_adapters)
    target_compile_options(test_message_adapters PRIVATE ${BEACON_LANDING_WARNINGS})
    target_link_libraries(test_message_adapters beacon_landing_ros gtest_main)
  endif()

  # Synthetic, consistent input for the pipeline gtest and the rostests' publisher.
  add_library(beacon_landing_test_scene STATIC test/ros/synthetic_scene.cpp)
  target_compile_options(beacon_landing_test_scene PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(beacon_landing_test_scene beacon_landing_core ${catkin_LIBRARIES} ${OpenCV_LIBS})
  add_dependencies(beacon_landing_test_scene ${catkin_EXPORTED_TARGETS})

  catkin_add_gtest(test_estimator_pipeline test/ros/test_estimator_pipeline.cpp)
  if(TARGET test_estimator_pipeline)
    target_compile_options(test_estimator_pipeline PRIVATE ${BEACON_LANDING_WARNINGS})
    target_link_libraries(test_estimator_pipeline beacon_landing_ros beacon_landing_test_scene gtest_main)
  endif()
  catkin_add_gtest(test_pipeline_bad_input test/ros/test_pipeline_bad_input.cpp)
  if(TARGET test_pipeline_bad_input)
    target_compile_options(test_pipeline_bad_input PRIVATE ${BEACON_LANDING_WARNINGS})
    target_link_libraries(test_pipeline_bad_input beacon_landing_ros beacon_landing_test_scene gtest_main)
  endif()

  add_executable(synthetic_input_publisher EXCLUDE_FROM_ALL test/ros/synthetic_input_publisher.cpp)
  target_compile_options(synthetic_input_publisher PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(synthetic_input_publisher beacon_landing_ros beacon_landing_test_scene ${catkin_LIBRARIES})
  add_dependencies(tests synthetic_input_publisher)

  find_package(rostest REQUIRED)
  # A gtest node run by rostest: <target> <launch file> <source> [targets the launch file starts...]
  function(beacon_landing_add_rostest target launch_file source)
    add_rostest_gtest(${target} ${launch_file} ${source})
    target_compile_options(${target} PRIVATE ${BEACON_LANDING_WARNINGS})
    target_link_libraries(${target} ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
    add_dependencies(${target} ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp ${ARGN})
  endfunction()

  beacon_landing_add_rostest(test_landing_estimator_ros test/ros/landing_estimator_nodelet.test
    test/ros/test_landing_estimator_ros.cpp synthetic_input_publisher beacon_landing_nodelets)
  add_rostest(test/ros/landing_estimator_node.test DEPENDENCIES test_landing_estimator_ros landing_estimator_node)
  beacon_landing_add_rostest(test_bad_input_ros test/ros/bad_input.test test/ros/test_bad_input_ros.cpp
    beacon_landing_nodelets synthetic_input_publisher)
  beacon_landing_add_rostest(test_estimator_outputs test/ros/estimator_outputs.test
    test/ros/test_estimator_outputs.cpp synthetic_input_publisher beacon_landing_nodelets)
  beacon_landing_add_rostest(test_reconfigure test/ros/reconfigure.test test/ros/test_reconfigure.cpp
    synthetic_input_publisher beacon_landing_nodelets)
  beacon_landing_add_rostest(test_vision_pose_bridge test/ros/vision_pose_bridge.test
    test/ros/test_vision_pose_bridge.cpp vision_pose_bridge)
  beacon_landing_add_rostest(test_bad_parameters test/ros/bad_parameters.test test/ros/test_bad_parameters.cpp
    beacon_landing_nodelets)
endif()
