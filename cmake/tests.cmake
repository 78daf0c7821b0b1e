# Tests of the ROS-free core. Each other layer registers its own tests in its own cmake file.
if(CATKIN_ENABLE_TESTING)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
  catkin_add_gtest(test_core
    test/core/test_camera_model.cpp
    test/core/test_beacon_detector.cpp
    test/core/test_nearest_light_field.cpp
    test/core/test_fast_sincos.cpp
    test/core/test_fast_exp.cpp
    test/core/test_fast_random.cpp
    test/core/test_particle_set.cpp
    test/core/test_motion_model.cpp
    test/core/test_particle_scoring.cpp
    test/core/test_landing_estimator.cpp
    test/core/test_exposure_controller.cpp
    test/core/test_approach_guidance.cpp
    test/core/test_integrity_monitor.cpp
    test/core/test_alias_monitor.cpp
    test/core/test_alias_probe_gate.cpp
    test/core/test_position_smoother.cpp
    test/core/test_altimeter_watch.cpp
    test/core/test_pose_refiner.cpp
    test/core/test_prior_track.cpp
    test/core/test_imu_buffer.cpp)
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
# than -O1) and passes BEACON_LANDING_SANITIZER_HOT_FLAGS (-O1) for the code where the tests
# spend their time (estimator, simulator, scorer, the tests' scene renderer, and the core tests,
# which render their frames in test/core/synthetic_scene.hpp: at -O0 its per-pixel noise, with
# std::generate_canonical's long-double log on every draw, took half of test_core's time), so
# that the suite still runs in minutes and the rostests keep their rates.
if(CATKIN_ENABLE_TESTING AND BEACON_LANDING_SANITIZER_HOT_FLAGS)
  set(hot_targets beacon_landing_core beacon_landing_sim beacon_landing_eval test_core
    test_steady_state_allocations)
  if(TARGET beacon_landing_test_scene)
    list(APPEND hot_targets beacon_landing_test_scene)
  endif()
  foreach(target ${hot_targets})
    target_compile_options(${target} PRIVATE ${BEACON_LANDING_SANITIZER_HOT_FLAGS})
  endforeach()
  # The calls an -O1 library makes to Eigen's and the standard library's out-of-line inline
  # functions would otherwise bind to the -O0 copies of the executable that loads it (ELF
  # interposition): the simulator's lens tables spent their time in unoptimised Eigen code of
  # test_beacon_landing_sim. -Bsymbolic-functions binds a library's function calls to its own
  # copies (data, such as function-local statics, stays shared).
  foreach(library beacon_landing_core beacon_landing_sim beacon_landing_eval)
    set_property(TARGET ${library} APPEND_STRING PROPERTY LINK_FLAGS " -Wl,-Bsymbolic-functions")
  endforeach()
endif()

# The libFuzzer harnesses (scripts/run_fuzz.sh) live in the sanitizer build and link its
# libraries, so that CI compiles the core and the ROS layer once for both. Those two carry
# libFuzzer's coverage instrumentation (harmless outside a fuzzer: the ASan runtime answers the
# callbacks); the harnesses are built only on request (target fuzz_harnesses).
if(CATKIN_ENABLE_TESTING AND BEACON_LANDING_SANITIZER_HOT_FLAGS AND BEACON_LANDING_FUZZ_HARNESSES)
  target_compile_options(beacon_landing_core PRIVATE -fsanitize=fuzzer-no-link)
  # At -O0 the adapters' unoptimised Eigen code made a comparison callback of every index check
  # (fuzz_adapters: 19 executions per second, 36 % of the time in the callbacks; 72 at -O1).
  target_compile_options(beacon_landing_ros PRIVATE -fsanitize=fuzzer-no-link ${BEACON_LANDING_SANITIZER_HOT_FLAGS})
  set_property(TARGET beacon_landing_ros APPEND_STRING PROPERTY LINK_FLAGS " -Wl,-Bsymbolic-functions")
  set(fuzz_harnesses fuzz_detector fuzz_adapters fuzz_pipeline)
  foreach(harness ${fuzz_harnesses})
    add_executable(${harness} EXCLUDE_FROM_ALL test/fuzz/${harness}.cpp)
    target_compile_options(${harness} PRIVATE ${BEACON_LANDING_WARNINGS} ${BEACON_LANDING_SANITIZER_HOT_FLAGS}
      -fsanitize=fuzzer-no-link)
    target_link_libraries(${harness} beacon_landing_ros beacon_landing_test_scene ${OpenCV_LIBS} -fsanitize=fuzzer)
    add_dependencies(${harness} ${PROJECT_NAME}_generate_messages_cpp)
  endforeach()
  add_custom_target(fuzz_harnesses DEPENDS ${fuzz_harnesses})
endif()
