# nusselt-bench — Google Benchmark timings of every predicate stage against CGAL (issue #2).
#
# Benchmarks are named <predicate>/<implementation>/<class>; see bench/src/bench_main.cc.
# bench/report_predicates.py turns a --benchmark_format=json run into the table and ratio checks.
if(NOT TARGET nusselt_verify_cases)
  message(FATAL_ERROR "bench/ needs the case generators of verify/ (target nusselt_verify_cases): "
                      "configure with NUSSELT_BUILD_VERIFY not OFF, or NUSSELT_BUILD_BENCH=OFF")
endif()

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
                                            benchmark::benchmark)
nusselt_target_options(nusselt-bench)
# polygon_bsp_build reads the shared scenes (cmake/NusseltScenes.cmake).
target_compile_definitions(nusselt-bench PRIVATE NUSSELT_SCENES_DIR="${NUSSELT_SCENES_DIR}")

# Recorded in the benchmark context ("nusselt_build") so a JSON file says how it was built.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _nusselt_bench_config)
set(_nusselt_bench_flags "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}, ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_nusselt_bench_config}} -ffp-contract=off")
string(REGEX REPLACE " +" " " _nusselt_bench_flags "${_nusselt_bench_flags}")
target_compile_definitions(nusselt-bench PRIVATE NUSSELT_BENCH_BUILD="${_nusselt_bench_flags}")

if(NUSSELT_BUILD_TESTS)
  # Smoke test: the binary starts, generates its cases and runs one benchmark briefly.
  # Google Benchmark 1.7 takes --benchmark_min_time as seconds (a plain double).
  add_test(NAME bench_smoke
           COMMAND nusselt-bench --benchmark_filter=orient/filtered/R --benchmark_min_time=0.01)
  add_test(NAME bench_clip_smoke
           COMMAND nusselt-bench --benchmark_filter=clip_intersection/.*/4 --benchmark_min_time=0.01)
endif()
