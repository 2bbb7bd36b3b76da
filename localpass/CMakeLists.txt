# localpass/: the `nusselt` command line. The library target nusselt::localpass (scene import,
# global and local pass, image output) comes with the renderer; for now only the executable.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PNG REQUIRED)

add_executable(nusselt
  app/main.cc
  app/orient_demo.cc
  app/png_image.cc)
# The demo compares against the naive double predicate, an internal stage of robust/.
target_link_libraries(nusselt PRIVATE nusselt_robust_internal CLI11::CLI11 nlohmann_json::nlohmann_json
                                      PNG::PNG)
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
endif()
