# verify/fuzz/ — the libFuzzer harnesses, built two ways:
#
# - with NUSSELT_FUZZ (the `fuzz` preset, clang): every target of the tree is compiled with
#   -fsanitize=fuzzer-no-link,address,undefined and each harness <name>_fuzzer links the fuzzing
#   engine. Run one: build/fuzz/verify/fuzz/predicates_fuzzer -max_total_time=60
#   verify/fuzz/corpus/predicates (clipper_fuzzer with corpus/clipper, obj_fuzzer with corpus/obj, xml_fuzzer with
#   corpus/xml).
# - otherwise, when the tests are built (any compiler): each harness links the one-input driver
#   replay_main.cc as <name>_fuzzer_replay, and ctest replays every saved input through it:
#   fuzz.<name>.regressions (regressions/<name>/, inputs that found bugs, one file a bug, named
#   for the rule it pins) and fuzz.<name>.corpus (corpus/<name>/, the seed corpus). Inputs of bugs
#   not fixed yet live in regressions/open/<name>/ and replay as fuzz.<name>.open.<file>, a test
#   that passes while the harness still fails on the input.
if(NUSSELT_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NUSSELT_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
endif()

set(NUSSELT_FUZZ_ENGINE "-fsanitize=fuzzer" CACHE STRING "Link flag of the fuzzing engine")
if(NUSSELT_FUZZ)
  add_custom_target(nusselt_fuzzers)
endif()

# nusselt_fuzzer(<name> <sources>...): the harness <name>_fuzzer (libFuzzer) or
# <name>_fuzzer_replay (one-input driver) with its replay tests. Link libraries with
# target_link_libraries(${NUSSELT_FUZZER_TARGET} ...) right after the call.
function(nusselt_fuzzer name)
  if(NUSSELT_FUZZ)
    set(target ${name}_fuzzer)
    add_executable(${target} ${ARGN})
    target_link_options(${target} PRIVATE ${NUSSELT_FUZZ_ENGINE})
    add_dependencies(nusselt_fuzzers ${target})
  else()
    set(target ${name}_fuzzer_replay)
    add_executable(${target} ${ARGN} replay_main.cc)
  endif()
  nusselt_target_options(${target})
  set(NUSSELT_FUZZER_TARGET ${target} PARENT_SCOPE)
  if(NOT NUSSELT_BUILD_TESTS)
    return()
  endif()
  # libFuzzer's own driver replays folders with -runs=0; ours takes files and folders alike.
  set(run $<TARGET_FILE:${target}>)
  if(NUSSELT_FUZZ)
    set(replay_flags -runs=0)
  endif()
  foreach(kind regressions corpus)
    if(kind STREQUAL "corpus")
      set(dir ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    else()
      set(dir ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    if(IS_DIRECTORY ${dir})
      add_test(NAME fuzz.${name}.${kind} COMMAND ${run} ${replay_flags} ${dir})
      set_tests_properties(fuzz.${name}.${kind} PROPERTIES TIMEOUT 300)
    endif()
  endforeach()
  file(GLOB open_inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/open/${name}/*)
  foreach(f ${open_inputs})
    get_filename_component(file ${f} NAME)
    # The harness aborts on a failing input: any non-zero status but the driver's usage error
    # (2) counts as the open failure; a fix makes this test fail until the file moves up to
    # regressions/<name>/.
    add_test(NAME fuzz.${name}.open.${file}
             COMMAND sh -c "\"$1\" \"$2\" >/dev/null 2>&1; s=$?; test $s -ne 0 -a $s -ne 2" sh
                     ${run} ${f})
  endforeach()
endfunction()

nusselt_fuzzer(predicates predicates_fuzzer.cc)
target_link_libraries(${NUSSELT_FUZZER_TARGET} PRIVATE nusselt::robust PkgConfig::GMPXX PkgConfig::GMP)

nusselt_fuzzer(clipper clipper_fuzzer.cc)
target_link_libraries(${NUSSELT_FUZZER_TARGET} PRIVATE nusselt::hemisphere nusselt_test_support)

nusselt_fuzzer(obj obj_fuzzer.cc)
target_link_libraries(${NUSSELT_FUZZER_TARGET} PRIVATE nusselt::scene)

nusselt_fuzzer(xml xml_fuzzer.cc)
target_link_libraries(${NUSSELT_FUZZER_TARGET} PRIVATE nusselt::scene)
