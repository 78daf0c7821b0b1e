# The ROS-free estimator core: Eigen and OpenCV only.
add_library(beacon_landing_core
  src/core/camera_model.cpp
  src/core/estimator_config.cpp
  src/core/beacon_detector.cpp
  src/core/nearest_light_field.cpp
  src/core/particle_set.cpp
  src/core/motion_model.cpp
  src/core/beacon_likelihood.cpp
  src/core/particle_scoring_avx2.cpp
  src/core/sensor_likelihoods.cpp
  src/core/pose_refiner.cpp
  src/core/pose_hypotheses.cpp
  src/core/prior_track.cpp
  src/core/position_smoother.cpp
  src/core/altimeter_watch.cpp
  src/core/imu_buffer.cpp
  src/core/saturation_analyzer.cpp
  src/core/exposure_controller.cpp
  src/core/approach_guidance.cpp
  src/core/integrity_monitor.cpp
  src/core/alias_monitor.cpp
  src/core/alias_probe_gate.cpp
  src/core/landing_estimator.cpp)
target_compile_options(beacon_landing_core PRIVATE ${BEACON_LANDING_WARNINGS})
# Nothing reads errno after a math call: without it sqrt vectorises and sin/cos pairs fuse.
target_compile_options(beacon_landing_core PRIVATE -fno-math-errno)
target_link_libraries(beacon_landing_core ${OpenCV_LIBS})
install(TARGETS beacon_landing_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
