# Tests of the ROS-free core. Each other layer registers its own tests in its own cmake file.
if(CATKIN_ENABLE_TESTING)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
  catkin_add_gtest(test_core
    test/core/test_camera_model.cpp
    test/core/test_beacon_detector.cpp
    test/core/test_nearest_light_field.cpp
    test/core/test_fast_sincos.cpp
    test/core/test_particle_set.cpp
    test/core/test_landing_estimator.cpp
    test/core/test_exposure_controller.cpp
    test/core/test_approach_guidance.cpp
    test/core/test_integrity_monitor.cpp
    test/core/test_position_smoother.cpp)
  target_compile_options(test_core PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(test_core beacon_landing_core gtest_main ${OpenCV_LIBS})
  # Issue 5: zero heap allocations per frame in steady tracking, counted by the benchmark's
  # replacement operator new.
  catkin_add_gtest(test_steady_state_allocations
    test/core/test_steady_state_allocations.cpp
    bench/alloc_counter.cpp)
  target_include_directories(test_steady_state_allocations PRIVATE bench)
  target_compile_options(test_steady_state_allocations PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(test_steady_state_allocations beacon_landing_core gtest_main ${OpenCV_LIBS})
endif()
