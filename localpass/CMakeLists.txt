# localpass/: nusselt::localpass (the global and local pass and image output, to come) and the
# `nusselt` command line.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PNG REQUIRED)

# The renderer: primary rays (raycast.h, camera.h), image files (image.h), the local passes and
# the frame pipeline (render.h).
add_library(nusselt_localpass
  src/bounded_gather.cc
  src/camera.cc
  src/image.cc
  src/raycast.cc
  src/render.cc)
add_library(nusselt::localpass ALIAS nusselt_localpass)
set_target_properties(nusselt_localpass PROPERTIES EXPORT_NAME localpass OUTPUT_NAME nusselt_localpass
                                                   POSITION_INDEPENDENT_CODE ON)
target_include_directories(nusselt_localpass PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nusselt_localpass PUBLIC nusselt::scene nusselt::octree PRIVATE PNG::PNG)
target_compile_features(nusselt_localpass PUBLIC cxx_std_20)
nusselt_target_options(nusselt_localpass)
install(TARGETS nusselt_localpass EXPORT nusselt-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nusselt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_executable(nusselt
  app/main.cc
  app/command_line.cc
  app/export_command.cc
  app/files.cc
  app/info_command.cc
  app/irradiance_command.cc
  app/lit_octree.cc
  app/radiosity_command.cc
  app/orient_demo.cc
  app/png_image.cc
  app/render_command.cc
  app/scene_args.cc)
# The demo compares against the naive double predicate, an internal stage of robust/.
target_link_libraries(nusselt PRIVATE nusselt_localpass nusselt_robust_internal CLI11::CLI11
                                      nlohmann_json::nlohmann_json PNG::PNG)
target_compile_definitions(nusselt PRIVATE NUSSELT_VERSION="${PROJECT_VERSION}")
# The command files all include CLI11 and nlohmann::json (header-only, most of their compile
# time): compiled in batches of four per translation unit, the headers are parsed three times
# instead of eleven (CI's cold build on 2 cores).
set_target_properties(nusselt PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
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

  # `nusselt irradiance` with an unknown option, on a scene and points that exist (so only the
  # option can make it fail): a usage error whose message names the option.
  set(_irr_dir ${CMAKE_CURRENT_BINARY_DIR}/irradiance-test)
  file(WRITE ${_irr_dir}/tri.obj "v 0 0 1\nv 0 1 1\nv 1 0 1\nf 1 2 3\n")
  file(WRITE ${_irr_dir}/points.json "[{\"p\": [0.25, 0.25, 0], \"n\": [0, 0, 1]}]\n")
  add_test(NAME localpass.irradiance_runs
           COMMAND nusselt irradiance ${_irr_dir}/tri.obj --points ${_irr_dir}/points.json --direct)
  set_tests_properties(localpass.irradiance_runs PROPERTIES PASS_REGULAR_EXPRESSION "\"covered\"")
  add_test(NAME localpass.irradiance_unknown_option
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:nusselt>
                   "-DARGS=irradiance|${_irr_dir}/tri.obj|--points|${_irr_dir}/points.json|--no-such-option"
                   -DSTATUS=usage "-DSTDERR=--no-such-option"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/test/expect_failure.cmake)
  add_test(NAME localpass.irradiance_missing_scene
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:nusselt>
                   "-DARGS=irradiance|no-such-scene.obj|--points|${_irr_dir}/points.json"
                   -DSTATUS=1 "-DSTDERR=no-such-scene.obj: cannot open"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/test/expect_failure.cmake)

  # Issue 10's must-show at a tiny size: the exact pass over the octree equals brute force at
  # random pixels of a --direct render of the living room (scripts/check_exact_vs_brute.py; the
  # full-size runs and the Cornell box are in the report).
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME localpass.exact_vs_brute_living_room
             COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_exact_vs_brute.py
                     builtin:living-room --nusselt $<TARGET_FILE:nusselt> --width 10 --height 8
                     --samples 20 --threads 2)
    set_tests_properties(localpass.exact_vs_brute_living_room PROPERTIES
      PASS_REGULAR_EXPRESSION "\nOK\n" TIMEOUT 120)
    # The same at the must-show's full size on the Cornell box (48 x 36, 200 pixels): its tall
    # box repeats its front face (OBJ line 155), which once made the octree see a coincident
    # patch from behind (octree/src/gather.cc). Skipped (ctest: 77) without the shared scenes.
    set(_cornell ${NUSSELT_SCENES_DIR}/cornell-box/CornellBox-Original.obj)
    if(EXISTS ${_cornell})
      add_test(NAME localpass.exact_vs_brute_cornell_box
               COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_exact_vs_brute.py
                       ${_cornell} --nusselt $<TARGET_FILE:nusselt> --threads 2 --
                       --allow-non-planar --camera 0,1,3.9,0,1,0,0,1,0,40)
      set_tests_properties(localpass.exact_vs_brute_cornell_box PROPERTIES
        PASS_REGULAR_EXPRESSION "\nOK\n" TIMEOUT 120)
    else()
      add_test(NAME localpass.exact_vs_brute_cornell_box
               COMMAND Python3::Interpreter -c "print('missing ${_cornell}'); raise SystemExit(77)")
      set_tests_properties(localpass.exact_vs_brute_cornell_box PROPERTIES SKIP_RETURN_CODE 77)
    endif()
  endif()

  # `nusselt info` and `nusselt radiosity`: a run on a tiny scene, then bad input, one row per
  # case: NAME, ARGS ('|'-separated), exit status (2: a bad option; 1: the scene cannot be
  # solved), text stderr must contain.
  set(_oct_dir ${CMAKE_CURRENT_BINARY_DIR}/octree-cli-test)
  file(WRITE ${_oct_dir}/tri.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
  add_test(NAME localpass.info_runs COMMAND nusselt info ${_oct_dir}/tri.obj --json)
  set_tests_properties(localpass.info_runs PROPERTIES
    PASS_REGULAR_EXPRESSION "\"polygons\":1,.*\"voxels\":1}")
  add_test(NAME localpass.info_living_room COMMAND nusselt info builtin:living-room --json)
  # Issue 9's must-show: 1,000 <= polygons <= 2,000 (2,000 itself is not matched) and at least
  # 2,000 patches (to 9,999) with the default parameters (the JSON keys are sorted).
  set_tests_properties(localpass.info_living_room PROPERTIES
    PASS_REGULAR_EXPRESSION "\"patches\":[2-9][0-9][0-9][0-9],\"polygons\":1[0-9][0-9][0-9],")
  set(_oct_rows
    "radiosity_no_emitter|radiosity|${_oct_dir}/tri.obj|--out|${_oct_dir}/s.json|1|no emitter"
    "info_unknown_builtin|info|builtin:no-such-room|2|unknown built-in scene 'no-such-room'"
    "radiosity_unknown_builtin|radiosity|builtin:no-such-room|--out|${_oct_dir}/s.json|2|unknown built-in scene"
    "info_zero_patch_size|info|${_oct_dir}/tri.obj|--max-patch-size|0|2|max-patch-size must be a positive finite number, got 0"
    "info_negative_patch_size|info|${_oct_dir}/tri.obj|--max-patch-size|-1|2|max-patch-size must be a positive finite number"
    "info_nan_patch_size|info|${_oct_dir}/tri.obj|--max-patch-size|nan|2|max-patch-size must be a positive finite number, got nan"
    "info_inf_energy_threshold|info|${_oct_dir}/tri.obj|--energy-threshold|inf|2|energy-threshold must be a positive finite number, got inf"
    "radiosity_zero_energy_threshold|radiosity|builtin:living-room|--energy-threshold|0|--out|${_oct_dir}/s.json|2|energy-threshold must be a positive finite number, got 0"
    "info_max_level_too_deep|info|${_oct_dir}/tri.obj|--max-level|39|2|max-level 39 is beyond what the coordinates allow"
    "info_max_level_out_of_range|info|${_oct_dir}/tri.obj|--max-level|41|2|max-level must be in [0, 40], got 41")
  foreach(_row IN LISTS _oct_rows)
    string(REPLACE "|" ";" _f "${_row}")
    list(POP_FRONT _f _name)
    list(POP_BACK _f _stderr)
    list(POP_BACK _f _status)
    list(JOIN _f "|" _args)
    add_test(NAME localpass.${_name}
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:nusselt> "-DARGS=${_args}"
                     -DSTATUS=${_status} "-DSTDERR=${_stderr}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/test/expect_failure.cmake)
  endforeach()

  # Library tests (GoogleTest): the renderer's pieces without the command line. Labelled
  # `library` like the other layers' unit tests, so that a sanitizer run can build and run just
  # these (.ci/run).
  add_executable(nusselt_localpass_test
    test/bounded_gather_test.cc
    test/camera_test.cc
    test/image_test.cc
    test/raycast_test.cc
    test/render_test.cc)
  # test_files.h (temporary folders) is shared with scene/test.
  target_include_directories(nusselt_localpass_test PRIVATE ${PROJECT_SOURCE_DIR}/scene/test)
  target_link_libraries(nusselt_localpass_test PRIVATE nusselt_localpass nusselt_test_support
                                                      PNG::PNG GTest::gtest_main)
  target_compile_definitions(nusselt_localpass_test PRIVATE
    NUSSELT_SCENES_DIR="${NUSSELT_SCENES_DIR}")
  nusselt_target_options(nusselt_localpass_test)
  gtest_discover_tests(nusselt_localpass_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS library)

  # Command-line tests (GoogleTest): they run the built `nusselt`.
  add_executable(nusselt_cli_test
    test/cli_errors_test.cc
    test/export_cli_test.cc
    test/irradiance_cli_test.cc
    test/render_cli_test.cc)
  target_include_directories(nusselt_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/scene/test)
  target_link_libraries(nusselt_cli_test PRIVATE nusselt_localpass nusselt_test_support
                                                nlohmann_json::nlohmann_json PNG::PNG
                                                GTest::gtest_main)
  target_compile_definitions(nusselt_cli_test PRIVATE
    NUSSELT_CLI="$<TARGET_FILE:nusselt>"
    NUSSELT_SCENES_DIR="${NUSSELT_SCENES_DIR}")
  add_dependencies(nusselt_cli_test nusselt)
  nusselt_target_options(nusselt_cli_test)
  # NO_PRETTY_VALUES: the table rows of cli_errors_test.cc are named CliErrors/CliTable.Row/NAME.
  gtest_discover_tests(nusselt_cli_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endif()
