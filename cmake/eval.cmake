# The scorer: estimates against ground truth, the accuracy report and the per-frame CSV.
# ROS-free (Eigen + beacon_landing_core).
add_library(beacon_landing_eval
  src/eval/trajectory.cpp
  src/eval/accuracy_report.cpp
  src/eval/report_render.cpp
  src/eval/frame_csv.cpp
  src/eval/cramer_rao.cpp
  src/eval/integrity_stats.cpp)
target_compile_options(beacon_landing_eval PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(beacon_landing_eval beacon_landing_core)
install(TARGETS beacon_landing_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_eval_scorer
    test/eval/test_trajectory.cpp
    test/eval/test_accuracy_report.cpp
    test/eval/test_cramer_rao.cpp)
  target_compile_options(test_eval_scorer PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(test_eval_scorer beacon_landing_eval gtest_main)

  # Measures the detector's centroid noise on the simulator's default scenario (the sigma of the
  # Cramer-Rao bound) and checks it against kMeasuredCentroidSigmaPx. Prints the per-range table.
  catkin_add_gtest(test_centroid_noise test/eval/test_centroid_noise.cpp TIMEOUT 300)
  target_compile_options(test_centroid_noise PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(test_centroid_noise beacon_landing_eval beacon_landing_sim gtest_main)
  target_compile_definitions(test_centroid_noise PRIVATE
    DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/default.yaml")
endif()

# The offline bag tool: the nodelet's pipeline driven from a bag, scored by the library above.
add_executable(landing_bag_eval
  src/tools/landing_bag_eval.cpp
  src/tools/bag_replay.cpp
  src/tools/bag_outputs.cpp)
target_compile_options(landing_bag_eval PRIVATE ${BEACON_LANDING_WARNINGS})
target_link_libraries(landing_bag_eval beacon_landing_eval beacon_landing_ros beacon_landing_params
  ${catkin_LIBRARIES})
add_dependencies(landing_bag_eval ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS landing_bag_eval RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/plot_landing.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # End to end: simulate the CI scenario, replay it through landing_bag_eval, check the report.
  catkin_add_gtest(test_bag_eval_ci test/eval/test_bag_eval_ci.cpp)
  target_compile_options(test_bag_eval_ci PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(test_bag_eval_ci ${catkin_LIBRARIES} gtest_main)
  # landing_sim_bag's path is fixed by catkin's layout; its target may be defined after this file.
  target_compile_definitions(test_bag_eval_ci PRIVATE
    LANDING_BAG_EVAL="$<TARGET_FILE:landing_bag_eval>"
    LANDING_SIM_BAG="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/landing_sim_bag"
    CI_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/ci_short.yaml"
    BAG_EVAL_CI_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_bag_eval_ci")
  add_dependencies(test_bag_eval_ci landing_bag_eval)
  # The reduced multi-seed evaluation (scripts/evaluate_accuracy.sh --quick --check loose).
  catkin_add_gtest(test_accuracy_quick test/eval/test_accuracy_quick.cpp TIMEOUT 240)
  target_compile_options(test_accuracy_quick PRIVATE ${BEACON_LANDING_WARNINGS})
  target_link_libraries(test_accuracy_quick gtest_main)
  target_compile_definitions(test_accuracy_quick PRIVATE
    EVALUATE_ACCURACY_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/evaluate_accuracy.sh"
    LANDING_BIN_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}"
    ACCURACY_QUICK_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_accuracy_quick")
  add_dependencies(test_accuracy_quick landing_bag_eval)
  function(beacon_landing_ci_needs_simulator)
    if(TARGET landing_sim_bag)
      add_dependencies(test_bag_eval_ci landing_sim_bag)
      add_dependencies(test_accuracy_quick landing_sim_bag)
    endif()
  endfunction()
  cmake_language(DEFER CALL beacon_landing_ci_needs_simulator)
endif()
