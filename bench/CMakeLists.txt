# nusselt-bench — Google Benchmark timings of every predicate stage against CGAL (issue #2).
#
# Benchmarks are named <predicate>/<implementation>/<class>; see bench/src/bench_main.cc.
# bench/report_predicates.py turns a --benchmark_format=json run into the table and ratio checks.
if(NOT TARGET nusselt_verify_cases)
  message(FATAL_ERROR "bench/ needs the case generators of verify/ (target nusselt_verify_cases): "
                      "configure with NUSSELT_BUILD_VERIFY not OFF, or NUSSELT_BUILD_BENCH=OFF")
endif()

find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

# The tolerance-curve study (`nusselt-bench curves`, src/curves/curves_command.h): a library of its
# own so that its unit tests (test/) reach the Monte Carlo gather and the error statistics.
add_library(nusselt_bench_curves STATIC
  src/curves/curves_command.cc
  src/curves/error_stats.cc
  src/curves/monte_carlo.cc)
target_include_directories(nusselt_bench_curves PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nusselt_bench_curves PUBLIC nusselt::localpass nusselt::octree nusselt::scene
                                           PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(nusselt_bench_curves PRIVATE
  NUSSELT_BENCH_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report/report.py")
nusselt_target_options(nusselt_bench_curves)

add_executable(nusselt-bench
  src/bench_main.cc
  src/orient_bench.cc
  src/plane_side_bench.cc
  src/implicit_side_bench.cc
  src/compare_along_arc_bench.cc
  src/clip_bench.cc
  src/irradiance_bench.cc
  src/polygon_bsp_bench.cc
  src/octree_bench.cc)
target_link_libraries(nusselt-bench PRIVATE nusselt_robust_internal nusselt_verify_cases nusselt_verify_nef nusselt::scene nusselt::octree
                                            nusselt_test_support CGAL::CGAL
                                            nusselt_bench_curves benchmark::benchmark)
nusselt_target_options(nusselt-bench)
# polygon_bsp_build reads the shared scenes (cmake/NusseltScenes.cmake).
target_compile_definitions(nusselt-bench PRIVATE NUSSELT_SCENES_DIR="${NUSSELT_SCENES_DIR}")

# Recorded in the benchmark context ("nusselt_build") so a JSON file says how it was built.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _nusselt_bench_config)
set(_nusselt_bench_flags "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}, ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_nusselt_bench_config}} -ffp-contract=off")
string(REGEX REPLACE " +" " " _nusselt_bench_flags "${_nusselt_bench_flags}")
target_compile_definitions(nusselt-bench PRIVATE NUSSELT_BENCH_BUILD="${_nusselt_bench_flags}")
target_compile_definitions(nusselt_bench_curves PRIVATE NUSSELT_BENCH_BUILD="${_nusselt_bench_flags}")

if(NUSSELT_BUILD_TESTS)
  # Smoke test: the binary starts, generates its cases and runs one benchmark briefly.
  # Google Benchmark 1.7 takes --benchmark_min_time as seconds (a plain double).
  add_test(NAME bench_smoke
           COMMAND nusselt-bench --benchmark_filter=orient/filtered/R --benchmark_min_time=0.01)
  add_test(NAME bench_clip_smoke
           COMMAND nusselt-bench --benchmark_filter=clip_intersection/.*/4 --benchmark_min_time=0.01)
endif()

if(NUSSELT_BUILD_TESTS)
  # The Monte Carlo gather and the error statistics of the curves study.
  add_executable(nusselt_bench_curves_test test/curves_test.cc)
  target_link_libraries(nusselt_bench_curves_test PRIVATE nusselt_bench_curves nusselt_test_support
                                                          GTest::gtest_main)
  nusselt_target_options(nusselt_bench_curves_test)
  gtest_discover_tests(nusselt_bench_curves_test DISCOVERY_TIMEOUT 60)

  # scripts/check_report.py (what CI runs on the --quick report) accepts a well-formed report and
  # rejects each defect it promises to catch.
  add_test(NAME bench.check_report
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/check_report_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/check_report.py)

  # The command line: usage errors exit 2 and name the option; a missing scene exits 1.
  set(_curves_fail ${PROJECT_SOURCE_DIR}/localpass/test/expect_failure.cmake)
  add_test(NAME bench.curves_bad_tolerance
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:nusselt-bench>
                   "-DARGS=curves|--out|${CMAKE_CURRENT_BINARY_DIR}/curves-bad|--tolerances|0.1,-1"
                   -DSTATUS=2 "-DSTDERR=--tolerances: '-1' is not a tolerance" -P ${_curves_fail})
  add_test(NAME bench.curves_bad_method
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:nusselt-bench>
                   "-DARGS=curves|--out|${CMAKE_CURRENT_BINARY_DIR}/curves-bad|--methods|eq9:paper"
                   -DSTATUS=2 "-DSTDERR='eq9:paper' is not BOUND:STOP" -P ${_curves_fail})
  add_test(NAME bench.curves_unknown_option
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:nusselt-bench>
                   "-DARGS=curves|--out|${CMAKE_CURRENT_BINARY_DIR}/curves-bad|--no-such-option"
                   -DSTATUS=2 "-DSTDERR=--no-such-option" -P ${_curves_fail})
  add_test(NAME bench.curves_missing_scene
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:nusselt-bench>
                   "-DARGS=curves|no-such-scene.obj|--out|${CMAKE_CURRENT_BINARY_DIR}/curves-bad"
                   -DSTATUS=1 "-DSTDERR=no-such-scene.obj: cannot open" -P ${_curves_fail})
endif()
