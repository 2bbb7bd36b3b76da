# tests/support/ — nusselt_test_support: what the unit tests, verify/'s references and harnesses
# and bench/ share (include/nusselt/test_support/): the split-mix random stream, 256-bit MPFR
# numbers, box and region builders. Test-only: not installed, and no core library links it, so
# the core never needs MPFR.
pkg_check_modules(NUSSELT_SUPPORT_MPFR REQUIRED mpfr)
add_library(nusselt_test_support STATIC src/mpfr_number.cc src/shapes.cc)
target_include_directories(nusselt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                       ${NUSSELT_SUPPORT_MPFR_INCLUDE_DIRS})
target_link_libraries(nusselt_test_support PUBLIC nusselt::hemisphere ${NUSSELT_SUPPORT_MPFR_LINK_LIBRARIES}
                                                  PkgConfig::GMP)
nusselt_target_options(nusselt_test_support)
