# beacon_landing_benchmarks (issue 5): one Google Benchmark executable, built only when Debian's
# libbenchmark-dev is installed; the AprilTag peer needs libapriltag-dev. Not part of `all`:
# scripts/run_benchmarks.sh builds the target by name and runs it.
find_package(benchmark QUIET)
find_path(BEACON_LANDING_APRILTAG_INCLUDE_DIR apriltag/apriltag.h)
find_library(BEACON_LANDING_APRILTAG_LIBRARY apriltag)
# image_u8 utilities (image_u8_destroy) live in the companion library.
find_library(BEACON_LANDING_APRILTAG_UTILS_LIBRARY apriltag-utils)
if(NOT benchmark_FOUND)
  message(STATUS "beacon_landing: Google Benchmark not found (libbenchmark-dev), no beacon_landing_benchmarks")
elseif(NOT BEACON_LANDING_APRILTAG_INCLUDE_DIR OR NOT BEACON_LANDING_APRILTAG_LIBRARY OR NOT BEACON_LANDING_APRILTAG_UTILS_LIBRARY)
  message(STATUS "beacon_landing: AprilTag not found (libapriltag-dev), no beacon_landing_benchmarks")
else()
  find_package(OpenCV REQUIRED COMPONENTS core imgproc)
  add_executable(beacon_landing_benchmarks EXCLUDE_FROM_ALL
    bench/benchmarks.cpp
    bench/sim_frames.cpp
    bench/straightforward.cpp
    bench/apriltag_peer.cpp
    bench/alloc_counter.cpp
    bench/exposure_benchmark.cpp)
  target_compile_options(beacon_landing_benchmarks PRIVATE ${BEACON_LANDING_WARNINGS} -O2)
  target_compile_definitions(beacon_landing_benchmarks PRIVATE BEACON_LANDING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(beacon_landing_benchmarks SYSTEM PRIVATE ${BEACON_LANDING_APRILTAG_INCLUDE_DIR})
  target_link_libraries(beacon_landing_benchmarks beacon_landing_sim beacon_landing_params beacon_landing_core
    benchmark::benchmark ${BEACON_LANDING_APRILTAG_LIBRARY} ${BEACON_LANDING_APRILTAG_UTILS_LIBRARY} ${OpenCV_LIBS})
  # The allocation tracer names the functions of the executable too.
  set_target_properties(beacon_landing_benchmarks PROPERTIES ENABLE_EXPORTS ON)
endif()
