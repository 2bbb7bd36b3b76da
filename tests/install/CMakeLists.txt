# Install test: `cmake --install` this build into a prefix inside the build tree, then configure,
# build and run a tiny downstream project that does find_package(nusselt CONFIG REQUIRED) and links
# nusselt::robust — exactly what an embedder does. The downstream build uses the same generator,
# compiler, build type and flags (so it also links under the asan preset's sanitizers).
add_test(NAME install.downstream
         COMMAND ${CMAKE_COMMAND}
                 "-DNUSSELT_BUILD_DIR=${CMAKE_BINARY_DIR}"
                 "-DNUSSELT_CONFIG=$<CONFIG>"
                 "-DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix"
                 "-DDOWNSTREAM_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream"
                 "-DDOWNSTREAM_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream-build"
                 "-DGENERATOR=${CMAKE_GENERATOR}"
                 "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
                 "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
                 "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake")
set_tests_properties(install.downstream PROPERTIES TIMEOUT 300 LABELS install)
