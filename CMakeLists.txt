cmake_minimum_required(VERSION 3.25)
project(nusselt VERSION 0.1.0 DESCRIPTION "Exact and error-bounded local illumination on robust spherical geometry"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(NusseltOptions)

option(NUSSELT_BUILD_TESTS "Build the unit tests (GoogleTest)" ON)
set(NUSSELT_BUILD_VERIFY "AUTO" CACHE STRING "Build verify/ (needs CGAL, MPFR): ON, OFF or AUTO")
set(NUSSELT_BUILD_BENCH "AUTO" CACHE STRING "Build bench/ (needs Google Benchmark, CGAL): ON, OFF or AUTO")
option(NUSSELT_WERROR "Treat warnings in our own code as errors" ON)
option(NUSSELT_FUZZ "Build the libFuzzer harnesses in verify/fuzz (clang; see the fuzz preset)" OFF)

# Core dependencies: GMP and GLM only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
find_package(glm CONFIG REQUIRED)

if(NUSSELT_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  include(NusseltScenes)
endif()

add_subdirectory(robust)
add_subdirectory(hemisphere)
add_subdirectory(scene)
add_subdirectory(octree)

# verify/ and bench/ need CGAL (and MPFR / Benchmark); they are optional so the core never needs them.
if(NOT NUSSELT_BUILD_VERIFY STREQUAL "OFF" OR NOT NUSSELT_BUILD_BENCH STREQUAL "OFF")
  find_package(CGAL CONFIG QUIET)
endif()
set(nusselt_with_verify OFF)
if(NUSSELT_BUILD_VERIFY STREQUAL "ON" OR (NUSSELT_BUILD_VERIFY STREQUAL "AUTO" AND CGAL_FOUND))
  if(NOT CGAL_FOUND)
    message(FATAL_ERROR "NUSSELT_BUILD_VERIFY=ON but CGAL was not found (apt-get install libcgal-dev)")
  endif()
  set(nusselt_with_verify ON)
endif()
# What the tests, verify/, bench/ and the libFuzzer harnesses share (test-only; needs MPFR).
if(NUSSELT_BUILD_TESTS OR nusselt_with_verify OR NUSSELT_FUZZ)
  add_subdirectory(tests/support)
endif()
if(nusselt_with_verify)
  add_subdirectory(verify)
else()
  message(STATUS "nusselt: verify/ skipped (CGAL not found)")
endif()
if(NOT NUSSELT_BUILD_BENCH STREQUAL "OFF")
  find_package(benchmark CONFIG QUIET)
endif()
if(NUSSELT_BUILD_BENCH STREQUAL "ON" OR (NUSSELT_BUILD_BENCH STREQUAL "AUTO" AND benchmark_FOUND AND CGAL_FOUND
                                          AND TARGET nusselt_verify_cases))
  if(NOT benchmark_FOUND OR NOT CGAL_FOUND OR NOT TARGET nusselt_verify_cases)
    message(FATAL_ERROR "NUSSELT_BUILD_BENCH=ON needs Google Benchmark, CGAL and verify/ "
                        "(apt-get install libbenchmark-dev libcgal-dev; NUSSELT_BUILD_VERIFY not OFF)")
  endif()
  add_subdirectory(bench)
else()
  message(STATUS "nusselt: bench/ skipped (Google Benchmark or CGAL not found)")
endif()

add_subdirectory(localpass)

# The libFuzzer harnesses (NUSSELT_FUZZ), or in a tests build their one-input replay of every
# saved input (verify/fuzz/CMakeLists.txt).
if(NUSSELT_FUZZ OR NUSSELT_BUILD_TESTS)
  add_subdirectory(verify/fuzz)
endif()

# ---- Installed CMake package: find_package(nusselt CONFIG REQUIRED) -> nusselt::robust ----
install(EXPORT nusselt-targets NAMESPACE nusselt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nusselt)
configure_package_config_file(cmake/nusselt-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/nusselt-config.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nusselt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nusselt-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nusselt-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/nusselt-config-version.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nusselt)

if(NUSSELT_BUILD_TESTS)
  add_subdirectory(tests/install)
endif()
