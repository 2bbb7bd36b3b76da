# verify/ — cross-checks of nusselt against independent exact evaluation (CGAL), case
# generators, and the nusselt-verify tool. Built only when CGAL is found (see the top level).

# Seeded case generators (cases.h). No CGAL: bench/ links this too.
add_library(nusselt_verify_cases STATIC src/cases.cc src/clip_cases.cc)
target_include_directories(nusselt_verify_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nusselt_verify_cases PUBLIC nusselt::robust nusselt_test_support)
nusselt_target_options(nusselt_verify_cases)

# Exact reference evaluation in CGAL rationals (reference.h names no CGAL type).
add_library(nusselt_verify_reference STATIC src/reference.cc)
target_link_libraries(nusselt_verify_reference PUBLIC nusselt_verify_cases PRIVATE CGAL::CGAL)
nusselt_target_options(nusselt_verify_reference)

# Nef_polyhedron_S2 reference for the boolean operations of hemisphere/boolean.h (nef_check.h
# names no CGAL type; bench/ links this too).
add_library(nusselt_verify_nef STATIC src/nef_check.cc)
target_link_libraries(nusselt_verify_nef PUBLIC nusselt_verify_cases nusselt::hemisphere PRIVATE CGAL::CGAL)
nusselt_target_options(nusselt_verify_nef)

# Exact references for the irradiance fuzz campaign (fuzz_reference.h names no CGAL or MPFR type):
# lone emitter, parallel rectangles, plane split against CGAL's exact kernel; MPFR through
# nusselt_test_support's wrapper.
add_library(nusselt_verify_fuzzref STATIC src/fuzz_reference.cc)
target_link_libraries(nusselt_verify_fuzzref PUBLIC nusselt_verify_cases nusselt::hemisphere
                                             PRIVATE CGAL::CGAL nusselt_test_support)
nusselt_target_options(nusselt_verify_fuzzref)
if(NUSSELT_BUILD_TESTS)
  add_executable(nusselt_verify_fuzzref_test test/fuzz_reference_test.cc)
  target_link_libraries(nusselt_verify_fuzzref_test PRIVATE nusselt_verify_fuzzref nusselt::scene
                                                            GTest::gtest_main)
  nusselt_target_options(nusselt_verify_fuzzref_test)
  gtest_discover_tests(nusselt_verify_fuzzref_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Threads REQUIRED)

# The campaigns of nusselt-verify (predicates, clip, fuzz), a library so tests can drive them.
add_library(nusselt_verify_campaigns STATIC
            src/predicate_campaign.cc src/clip_campaign.cc src/fuzz_case.cc src/fuzz_generate.cc
            src/fuzz_checks.cc src/fuzz_campaign.cc)
target_link_libraries(nusselt_verify_campaigns PUBLIC nusselt_verify_reference nusselt_verify_cases
                                                      nusselt_verify_nef nusselt_verify_fuzzref
                                                      nusselt::scene nusselt::octree
                                                      nlohmann_json::nlohmann_json
                                                      Threads::Threads)
nusselt_target_options(nusselt_verify_campaigns)

add_executable(nusselt-verify src/main.cc)
target_link_libraries(nusselt-verify PRIVATE nusselt_verify_campaigns CLI11::CLI11)
nusselt_target_options(nusselt-verify)
install(TARGETS nusselt-verify RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(NUSSELT_BUILD_TESTS)
  add_executable(nusselt_verify_test test/predicates_crosscheck_test.cc)
  target_link_libraries(nusselt_verify_test PRIVATE nusselt_verify_reference nusselt_verify_cases
                                                    nusselt_robust_internal GTest::gtest_main)
  nusselt_target_options(nusselt_verify_test)
  gtest_discover_tests(nusselt_verify_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

  # The command-line campaign on every class: exit status 0 means no disagreement.
  foreach(cls R D Z X)
    add_test(NAME verify_predicates_cli_${cls}
             COMMAND nusselt-verify predicates --cases 20000 --seed 1 --class ${cls} --no-progress
                     --out ${CMAKE_CURRENT_BINARY_DIR}/verify-out)
    set_tests_properties(verify_predicates_cli_${cls} PROPERTIES TIMEOUT 300)
  endforeach()
  # Boolean operations against Nef_polyhedron_S2 on a few pairs of every class (Nef_S2 needs
  # milliseconds per operation; the >= 10,000-pair campaign is run by hand, see clip_campaign.h).
  add_test(NAME verify_clip_cli
           COMMAND nusselt-verify clip --pairs 12 --seed 1 --no-progress
                   --out ${CMAKE_CURRENT_BINARY_DIR}/verify-out)
  set_tests_properties(verify_clip_cli PROPERTIES TIMEOUT 300)
  add_test(NAME verify_clip_cli_bad_class
           COMMAND sh -c "\"$1\" clip --pairs 1 --class nope; test $? -eq 2" sh
                   $<TARGET_FILE:nusselt-verify>)
  # The fuzz campaign, short, over every class, and the reproducers of fixed bugs replayed.
  add_test(NAME verify_fuzz_cli
           COMMAND nusselt-verify fuzz --seconds 15 --seed 1 --threads 2 --no-progress
                   --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz-out)
  set_tests_properties(verify_fuzz_cli PROPERTIES TIMEOUT 300)
  file(GLOB nusselt_regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*.json)
  foreach(f ${nusselt_regressions})
    get_filename_component(name ${f} NAME_WE)
    add_test(NAME verify_replay_${name} COMMAND nusselt-verify replay ${f})
  endforeach()
  # An open disagreement replays as one (exit status 1), so the reproducers stay meaningful; a
  # fix makes its test fail until the file moves up to regressions/.
  file(GLOB nusselt_open ${CMAKE_CURRENT_SOURCE_DIR}/regressions/open/*.json)
  foreach(f ${nusselt_open})
    get_filename_component(name ${f} NAME_WE)
    add_test(NAME verify_replay_open_${name}
             COMMAND sh -c "\"$1\" replay \"$2\" >/dev/null; test $? -eq 1" sh
                     $<TARGET_FILE:nusselt-verify> ${f})
  endforeach()
  # A malformed reproducer is an I/O error naming the file (exit status 3).
  add_test(NAME verify_replay_bad_file
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test/replay_bad_file.sh $<TARGET_FILE:nusselt-verify>
                   ${CMAKE_CURRENT_BINARY_DIR}/replay-bad)
  # A bad class is a usage error (exit status 2, not 0).
  add_test(NAME verify_predicates_cli_bad_class
           COMMAND sh -c "\"$1\" predicates --cases 10 --class Q; test $? -eq 2" sh
                   $<TARGET_FILE:nusselt-verify>)
endif()
