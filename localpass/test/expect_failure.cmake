# expect_failure.cmake — runs a command that must fail in a given way (ctest's WILL_FAIL accepts
# any failure, even one for another reason).
#
#   cmake -DCOMMAND=exe "-DARGS=a|b|c" -DSTATUS=1|usage "-DSTDERR=text" -P expect_failure.cmake
#
# Passes when the command exits with STATUS (a number, or `usage`: 2, the usage error of
# localpass/app/command_line.h), prints nothing on stdout, and its stderr contains STDERR (plain
# text, not a regex).
cmake_minimum_required(VERSION 3.25)

foreach(var COMMAND STATUS STDERR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "expect_failure.cmake: ${var} is not set")
  endif()
endforeach()
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND "${COMMAND}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(run "${COMMAND} ${args}\n--- exit status ${rc}\n--- stdout\n${out}\n--- stderr\n${err}")
if(STATUS STREQUAL "usage")
  set(STATUS 2)
endif()
if(NOT rc STREQUAL STATUS)
  message(FATAL_ERROR "expected exit status ${STATUS}:\n${run}")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "expected nothing on stdout:\n${run}")
endif()
string(FIND "${err}" "${STDERR}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "expected stderr to contain '${STDERR}':\n${run}")
endif()
message(STATUS "failed as expected (exit status ${rc}, stderr names '${STDERR}')")
