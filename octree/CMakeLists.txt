# nusselt::octree — patches, the energy octree (eq. 5, 6), voxel bounds (eq. 7, 8, conservative),
# the exact gather over the octree, the coarse radiosity solution and SOLUTION.json.
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_library(nusselt_octree
  src/bounds.cc
  src/gather.cc
  src/octree.cc
  src/radiosity.cc
  src/solution.cc)
add_library(nusselt::octree ALIAS nusselt_octree)
set_target_properties(nusselt_octree PROPERTIES EXPORT_NAME octree OUTPUT_NAME nusselt_octree
                                                POSITION_INDEPENDENT_CODE ON)
target_include_directories(nusselt_octree PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann_json is header-only and used in solution.cc only: not needed by users of the package.
target_link_libraries(nusselt_octree PUBLIC nusselt::scene nusselt::hemisphere Threads::Threads
                                     PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_features(nusselt_octree PUBLIC cxx_std_20)
nusselt_target_options(nusselt_octree)
install(TARGETS nusselt_octree EXPORT nusselt-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nusselt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(NUSSELT_BUILD_TESTS)
  add_executable(nusselt_octree_test
    test/octree_test.cc)
  target_link_libraries(nusselt_octree_test PRIVATE nusselt_octree nusselt_test_support
                                                    GTest::gtest_main)
  target_compile_definitions(nusselt_octree_test PRIVATE NUSSELT_SCENES_DIR="${NUSSELT_SCENES_DIR}")
  nusselt_target_options(nusselt_octree_test)
  gtest_discover_tests(nusselt_octree_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS library)
endif()
