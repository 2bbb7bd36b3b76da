# nusselt::robust — exact spherical predicates (GMP + GLM only).
add_library(nusselt_robust
  src/error.cc
  src/predicates.cc
  src/triage.cc
  src/refine.cc
  src/constructions.cc
  src/exact_expansion.cc
  src/exact_gmp.cc)
add_library(nusselt::robust ALIAS nusselt_robust)
set_target_properties(nusselt_robust PROPERTIES EXPORT_NAME robust OUTPUT_NAME nusselt_robust
                                                POSITION_INDEPENDENT_CODE ON)
target_include_directories(nusselt_robust PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nusselt_robust PUBLIC glm::glm PRIVATE PkgConfig::GMPXX PkgConfig::GMP)
target_compile_features(nusselt_robust PUBLIC cxx_std_20)
nusselt_target_options(nusselt_robust)

install(TARGETS nusselt_robust EXPORT nusselt-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nusselt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Internal target: reach each stage (triage, exact, expansion, GMP) from tests and benchmarks.
add_library(nusselt_robust_internal INTERFACE)
target_include_directories(nusselt_robust_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nusselt_robust_internal INTERFACE nusselt_robust)

if(NUSSELT_BUILD_TESTS)
  add_executable(nusselt_robust_test
    test/predicates_test.cc
    test/stages_test.cc
    test/expansion_test.cc
    test/constructions_test.cc)
  target_link_libraries(nusselt_robust_test PRIVATE nusselt_robust_internal nusselt_test_support PkgConfig::GMP
                                                 GTest::gtest_main)
  nusselt_target_options(nusselt_robust_test)
  gtest_discover_tests(nusselt_robust_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS library)
endif()
