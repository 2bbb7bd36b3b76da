# nusselt::scene — the one scene model (faces, materials, camera), its readers (OBJ + MTL,
# Mitsuba XML, the built-in living room), the face rules every reader applies, and ExactScene:
# the exact brute-force irradiance over a scene's faces.
# Debian's libtinyobjloader-dev exports tinyobjloader::tinyobjloader (float) and
# tinyobjloader::tinyobjloader_double (TINYOBJLOADER_USE_DOUBLE); we read in double.
find_package(tinyobjloader CONFIG REQUIRED)
# Debian's libpugixml-dev exports pugixml::pugixml (the Mitsuba XML reader).
find_package(pugixml CONFIG REQUIRED)

add_library(nusselt_scene
  src/builtin.cc
  src/exact_scene.cc
  src/export.cc
  src/load.cc
  src/mitsuba.cc
  src/obj_loader.cc
  src/scene.cc
  src/validate.cc)
add_library(nusselt::scene ALIAS nusselt_scene)
set_target_properties(nusselt_scene PROPERTIES EXPORT_NAME scene OUTPUT_NAME nusselt_scene
                                               POSITION_INDEPENDENT_CODE ON)
target_include_directories(nusselt_scene PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nusselt_scene PUBLIC nusselt::hemisphere PRIVATE tinyobjloader::tinyobjloader_double
                                                                 pugixml::pugixml)
target_compile_features(nusselt_scene PUBLIC cxx_std_20)
nusselt_target_options(nusselt_scene)
install(TARGETS nusselt_scene EXPORT nusselt-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nusselt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(NUSSELT_BUILD_TESTS)
  # Reader, LoadScene and ExactScene tests. The reader tests on the shared scenes need
  # NUSSELT_SCENES_DIR (cmake/NusseltScenes.cmake); without it they skip, saying why.
  add_executable(nusselt_scene_test
    test/builtin_test.cc
    test/export_test.cc
    test/irradiance_test.cc
    test/load_test.cc
    test/mitsuba_test.cc
    test/obj_loader_test.cc)
  target_link_libraries(nusselt_scene_test PRIVATE nusselt_scene GTest::gtest_main)
  target_compile_definitions(nusselt_scene_test PRIVATE NUSSELT_SCENES_DIR="${NUSSELT_SCENES_DIR}")
  nusselt_target_options(nusselt_scene_test)
  gtest_discover_tests(nusselt_scene_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS library)
endif()
