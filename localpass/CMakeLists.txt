# localpass/: nusselt::localpass (scene import; later patching, global and local pass, image
# output) and the `nusselt` command line.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PNG REQUIRED)
# Debian's libtinyobjloader-dev exports tinyobjloader::tinyobjloader (float) and
# tinyobjloader::tinyobjloader_double (TINYOBJLOADER_USE_DOUBLE); we read in double.
find_package(tinyobjloader CONFIG REQUIRED)

add_library(nusselt_localpass
  src/obj_loader.cc)
add_library(nusselt::localpass ALIAS nusselt_localpass)
set_target_properties(nusselt_localpass PROPERTIES EXPORT_NAME localpass OUTPUT_NAME nusselt_localpass
                                                   POSITION_INDEPENDENT_CODE ON)
target_include_directories(nusselt_localpass PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nusselt_localpass PUBLIC nusselt::hemisphere PRIVATE tinyobjloader::tinyobjloader_double)
target_compile_features(nusselt_localpass PUBLIC cxx_std_20)
nusselt_target_options(nusselt_localpass)
install(TARGETS nusselt_localpass EXPORT nusselt-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nusselt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_executable(nusselt
  app/main.cc
  app/irradiance_command.cc
  app/orient_demo.cc
  app/png_image.cc)
# The demo compares against the naive double predicate, an internal stage of robust/.
target_link_libraries(nusselt PRIVATE nusselt_localpass nusselt_robust_internal CLI11::CLI11
                                      nlohmann_json::nlohmann_json PNG::PNG)
target_compile_definitions(nusselt PRIVATE NUSSELT_VERSION="${PROJECT_VERSION}")
nusselt_target_options(nusselt)
install(TARGETS nusselt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(NUSSELT_BUILD_TESTS)
  # The demo runs, writes its image, finds naive errors and an exact map equal to the closed form
  # (the demo itself exits 1 when the exact map is wrong).
  add_test(NAME localpass.demo
           COMMAND nusselt demo --json --out ${CMAKE_CURRENT_BINARY_DIR}/demo-test)
  set_tests_properties(localpass.demo PROPERTIES
    FAIL_REGULAR_EXPRESSION "\"naive_wrong\": 0,;\"exact_matches_closed_form\": false")
  add_test(NAME localpass.demo_image
           COMMAND ${CMAKE_COMMAND} -DFILE=${CMAKE_CURRENT_BINARY_DIR}/demo-test/demo-orient.png
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/test/check_png.cmake)
  set_tests_properties(localpass.demo_image PROPERTIES DEPENDS localpass.demo)
  # Unknown options are an error with a non-zero exit status.
  add_test(NAME localpass.unknown_option COMMAND nusselt demo --no-such-option)
  set_tests_properties(localpass.unknown_option PROPERTIES WILL_FAIL TRUE)
  add_test(NAME localpass.no_subcommand COMMAND nusselt)
  set_tests_properties(localpass.no_subcommand PROPERTIES WILL_FAIL TRUE)

  # `nusselt irradiance` on the shared Cornell box (when present): runs, names the non-planar face
  # without --allow-non-planar, rejects unknown options.
  set(NUSSELT_SCENES_DIR "/work/shared/scenes" CACHE PATH "Folder of the shared test scenes (optional)")
  add_test(NAME localpass.irradiance_unknown_option
           COMMAND nusselt irradiance x.obj --points p.json --no-such-option)
  set_tests_properties(localpass.irradiance_unknown_option PROPERTIES WILL_FAIL TRUE)
  add_test(NAME localpass.irradiance_missing_scene
           COMMAND nusselt irradiance no-such-scene.obj --points no-such-points.json)
  set_tests_properties(localpass.irradiance_missing_scene PROPERTIES WILL_FAIL TRUE)

  # Library and command tests (GoogleTest); the CLI tests run the built `nusselt`.
  add_executable(nusselt_localpass_test
    test/obj_loader_test.cc
    test/irradiance_cli_test.cc)
  target_link_libraries(nusselt_localpass_test PRIVATE nusselt_localpass nlohmann_json::nlohmann_json
                                                      GTest::gtest_main)
  target_compile_definitions(nusselt_localpass_test PRIVATE
    NUSSELT_CLI="$<TARGET_FILE:nusselt>"
    NUSSELT_SCENES_DIR="${NUSSELT_SCENES_DIR}")
  add_dependencies(nusselt_localpass_test nusselt)
  nusselt_target_options(nusselt_localpass_test)
  gtest_discover_tests(nusselt_localpass_test DISCOVERY_TIMEOUT 60)
endif()
