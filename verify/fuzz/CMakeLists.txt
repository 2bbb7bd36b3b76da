# libFuzzer harnesses (clang only), built by the `fuzz` preset: every target of the tree is then
# compiled with -fsanitize=fuzzer-no-link,address,undefined and each harness links the fuzzer.
# Run one: build/fuzz/verify/fuzz/predicates_fuzzer -max_total_time=60 verify/fuzz/corpus/predicates
# (clipper_fuzzer with corpus/clipper, obj_fuzzer with corpus/obj; inputs that found library bugs
# are kept in regressions/<harness>/).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NUSSELT_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
endif()

set(NUSSELT_FUZZ_ENGINE "-fsanitize=fuzzer" CACHE STRING "Link flag of the fuzzing engine")
add_custom_target(nusselt_fuzzers)

function(nusselt_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE ${NUSSELT_FUZZ_ENGINE})
  add_dependencies(nusselt_fuzzers ${name})
  nusselt_target_options(${name})
endfunction()

nusselt_fuzzer(predicates_fuzzer predicates_fuzzer.cc)
target_link_libraries(predicates_fuzzer PRIVATE nusselt::robust PkgConfig::GMPXX PkgConfig::GMP)

nusselt_fuzzer(clipper_fuzzer clipper_fuzzer.cc)
target_link_libraries(clipper_fuzzer PRIVATE nusselt::hemisphere)

nusselt_fuzzer(obj_fuzzer obj_fuzzer.cc)
target_link_libraries(obj_fuzzer PRIVATE nusselt::scene)
