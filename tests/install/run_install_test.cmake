# run_install_test.cmake — driven by ctest (see CMakeLists.txt beside this file).
#
# Inputs (-D): NUSSELT_BUILD_DIR, NUSSELT_CONFIG, PREFIX, DOWNSTREAM_SOURCE_DIR,
# DOWNSTREAM_BINARY_DIR, GENERATOR, MAKE_PROGRAM, CXX_COMPILER, BUILD_TYPE, CXX_FLAGS,
# EXE_LINKER_FLAGS.
#
# Steps: fresh prefix -> cmake --install -> configure downstream against the prefix only (no
# package registry, nusselt_DIR must lie inside the prefix) -> build -> run.
cmake_minimum_required(VERSION 3.25)

foreach(var NUSSELT_BUILD_DIR PREFIX DOWNSTREAM_SOURCE_DIR DOWNSTREAM_BINARY_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: ${var} is not set")
  endif()
endforeach()

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: step '${name}' failed (${rc}):\n${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  message(STATUS "install test: ${name}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# 1. Install the current build into a fresh prefix.
file(REMOVE_RECURSE "${PREFIX}" "${DOWNSTREAM_BINARY_DIR}")
set(config_args)
if(NUSSELT_CONFIG)
  set(config_args --config "${NUSSELT_CONFIG}")
endif()
run_step(install "${CMAKE_COMMAND}" --install "${NUSSELT_BUILD_DIR}" --prefix "${PREFIX}" ${config_args})

# 2. Configure the downstream project with the same toolchain, finding nusselt in PREFIX only.
set(configure_args
    -S "${DOWNSTREAM_SOURCE_DIR}" -B "${DOWNSTREAM_BINARY_DIR}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_PREFIX_PATH=${PREFIX}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(BUILD_TYPE)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
run_step(configure "${CMAKE_COMMAND}" ${configure_args})

file(STRINGS "${DOWNSTREAM_BINARY_DIR}/CMakeCache.txt" nusselt_dir_line REGEX "^nusselt_DIR:")
string(REGEX REPLACE "^nusselt_DIR:[A-Z]+=" "" nusselt_dir "${nusselt_dir_line}")
file(REAL_PATH "${PREFIX}" real_prefix)
if(EXISTS "${nusselt_dir}")
  file(REAL_PATH "${nusselt_dir}" nusselt_dir)
endif()
string(FIND "${nusselt_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install test: downstream found nusselt at '${nusselt_dir}', not in '${real_prefix}'")
endif()
message(STATUS "install test: nusselt_DIR = ${nusselt_dir}")

# 3. Build and run it.
run_step(build "${CMAKE_COMMAND}" --build "${DOWNSTREAM_BINARY_DIR}" ${config_args})
set(exe "${DOWNSTREAM_BINARY_DIR}/downstream")
if(NUSSELT_CONFIG AND NOT EXISTS "${exe}" AND EXISTS "${DOWNSTREAM_BINARY_DIR}/${NUSSELT_CONFIG}/downstream")
  set(exe "${DOWNSTREAM_BINARY_DIR}/${NUSSELT_CONFIG}/downstream")
endif()
run_step(run "${exe}")
message(STATUS "install test: downstream says: ${step_output}")
