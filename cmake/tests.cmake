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
    test/core/test_position_smoother.cpp
    test/core/test_prior_track.cpp)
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

# scripts/run_sanitizers.sh builds everything at -O0 (with UBSan three times faster to compile
# than -O1) and passes BEACON_LANDING_SANITIZER_HOT_FLAGS (-O1) for the libraries where the tests
# spend their time (estimator, simulator, scorer, the tests' scene renderer), so that the suite
# still runs in minutes and the rostests keep their rates. The targets of several files whose
# files also compile as one (no clashing file-local names) are built as one unit there: the
# ROS and gtest headers are parsed once per target instead of once per file.
if(CATKIN_ENABLE_TESTING AND BEACON_LANDING_SANITIZER_HOT_FLAGS)
  set_target_properties(beacon_landing_params beacon_landing_eval beacon_landing_ros test_core
    test_eval_scorer test_beacon_landing_sim landing_bag_eval PROPERTIES UNITY_BUILD ON)
  set(hot_targets beacon_landing_core beacon_landing_sim beacon_landing_eval)
  if(TARGET beacon_landing_test_scene)
    list(APPEND hot_targets beacon_landing_test_scene)
  endif()
  foreach(target ${hot_targets})
    target_compile_options(${target} PRIVATE ${BEACON_LANDING_SANITIZER_HOT_FLAGS})
  endforeach()
endif()
