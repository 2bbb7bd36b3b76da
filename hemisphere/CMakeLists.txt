# nusselt::hemisphere — spherical polygons seen from x, clipping, visibility, form factors, and the
# 3D BSP of convex planar pieces (no scene model: that is scene/).
add_library(nusselt_hemisphere
  src/angular_tests.cc
  src/arc_classification.cc
  src/boolean.cc
  src/convex_polygon.cc
  src/coverage.cc
  src/face_decomposition.cc
  src/form_factor.cc
  src/overlay.cc
  src/point_location.cc
  src/polygon_bsp.cc
  src/projection.cc
  src/region.cc
  src/region_validity.cc)
add_library(nusselt::hemisphere ALIAS nusselt_hemisphere)
set_target_properties(nusselt_hemisphere PROPERTIES EXPORT_NAME hemisphere OUTPUT_NAME nusselt_hemisphere
                                                    POSITION_INDEPENDENT_CODE ON)
target_include_directories(nusselt_hemisphere PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nusselt_hemisphere PUBLIC nusselt::robust)
target_compile_features(nusselt_hemisphere PUBLIC cxx_std_20)
nusselt_target_options(nusselt_hemisphere)

install(TARGETS nusselt_hemisphere EXPORT nusselt-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nusselt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(NUSSELT_BUILD_TESTS)
  # MPFR (through nusselt_test_support) is a test-only dependency: the 256-bit reference
  # evaluation of Lambert's formula.
  add_executable(nusselt_hemisphere_test
    test/boolean_test.cc
    test/form_factor_test.cc
    test/coverage_test.cc
    test/face_decomposition_test.cc)
  target_link_libraries(nusselt_hemisphere_test PRIVATE nusselt_hemisphere nusselt_test_support GTest::gtest_main)
  nusselt_target_options(nusselt_hemisphere_test)
  gtest_discover_tests(nusselt_hemisphere_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS library)
endif()
