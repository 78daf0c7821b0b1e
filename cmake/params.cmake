# Parameter loading shared by the nodelet and the offline tools: ROS-free (yaml-cpp + core).
add_library(beacon_landing_params
  src/params/yaml_parameter_reader.cpp
  src/params/config_loader.cpp)
target_compile_options(beacon_landing_params PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(beacon_landing_params beacon_landing_core ${YAML_CPP_LIBRARIES})
install(TARGETS beacon_landing_params
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_config_loader test/ros/test_config_loader.cpp)
  if(TARGET test_config_loader)
    target_compile_options(test_config_loader PRIVATE ${BEACON_LANDING_WARNINGS})
    target_link_libraries(test_config_loader beacon_landing_params gtest_main)
    target_compile_definitions(test_config_loader PRIVATE
      BEACON_LANDING_CONFIG_FILE="${PROJECT_SOURCE_DIR}/config/landing_estimator.yaml"
      BEACON_LANDING_CONFIG_HEADER="${PROJECT_SOURCE_DIR}/include/beacon_landing/core/estimator_config.hpp"
      BEACON_LANDING_EXPOSURE_HEADER="${PROJECT_SOURCE_DIR}/include/beacon_landing/core/exposure_controller.hpp")
  endif()
endif()
