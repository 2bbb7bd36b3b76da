# python/ — the nanobind module nusselt._core, built by scikit-build-core (pyproject.toml).
#
# The repository root is added as a subdirectory (EXCLUDE_FROM_ALL: only what the module needs is
# built; tests, verify/ and bench/ off), so the module links the same static libraries
# nusselt::robust, ::hemisphere, ::scene, ::octree and ::localpass as every other user. At run time
# the module needs Debian's GMP (libgmp.so) and the C++ runtime only:
#   - the nusselt libraries are static archives (position-independent code);
#   - Debian ships tinyobjloader as a shared library only, so this build compiles its
#     implementation from Debian's header (src/tinyobjloader.cc) into a static archive and
#     defines the imported targets the scene/ build asks for as aliases of it (the package's
#     export file then sees them defined and adds nothing);
#   - pugixml is linked from Debian's static archive (pugixml::static);
#   - nusselt::localpass links libpng for its image files, which the module does not write: the
#     module links with --as-needed, so libpng is not among its run-time dependencies.
#
# NUSSELT_PYTHON_TEST_HELPER=ON also builds clip_areas (tests/clip_areas.cc, not installed): the
# C++ API's areas for the pytest comparison (scripts/test.sh turns it on).
cmake_minimum_required(VERSION 3.25)
project(nusselt_python LANGUAGES CXX)

option(NUSSELT_PYTHON_TEST_HELPER "Build the C++ helper clip_areas for the pytest suite" OFF)

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(nanobind CONFIG REQUIRED)

# ---- tinyobjloader, static (see above) ----
find_path(NUSSELT_TINYOBJLOADER_INCLUDE tiny_obj_loader.h REQUIRED)
add_library(nusselt_py_tinyobjloader_double STATIC src/tinyobjloader.cc)
target_include_directories(nusselt_py_tinyobjloader_double SYSTEM PUBLIC ${NUSSELT_TINYOBJLOADER_INCLUDE})
target_compile_definitions(nusselt_py_tinyobjloader_double PUBLIC TINYOBJLOADER_USE_DOUBLE)
set_target_properties(nusselt_py_tinyobjloader_double PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The float variant is not used by nusselt; an empty target (a use would fail to link).
add_library(nusselt_py_tinyobjloader_float INTERFACE)
add_library(tinyobjloader::tinyobjloader_double ALIAS nusselt_py_tinyobjloader_double)
add_library(tinyobjloader::tinyobjloader ALIAS nusselt_py_tinyobjloader_float)
# pugixml (the Mitsuba reader): Debian ships a static archive too; point the target scene/
# links at it. Found here first, so scene/'s find_package sees the targets defined.
find_package(pugixml CONFIG REQUIRED)
set_target_properties(pugixml::pugixml PROPERTIES INTERFACE_LINK_LIBRARIES pugixml::static)
# The repository's install(EXPORT) lists nusselt_scene, which now links this archive, so it must
# be in that export set too; its component is not one the wheel installs.
install(TARGETS nusselt_py_tinyobjloader_double EXPORT nusselt-targets
        ARCHIVE DESTINATION lib COMPONENT unused)

# ---- the C++ libraries ----
set(NUSSELT_BUILD_TESTS OFF)
set(NUSSELT_BUILD_VERIFY OFF)
set(NUSSELT_BUILD_BENCH OFF)
set(NUSSELT_FUZZ OFF)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. nusselt EXCLUDE_FROM_ALL)

# ---- the module ----
nanobind_add_module(_core NB_STATIC NOMINSIZE
  src/module.cc
  src/errors.cc
  src/predicates.cc
  src/region.cc
  src/scene.cc)
target_link_libraries(_core PRIVATE nusselt::localpass nusselt::octree nusselt::scene)
target_link_options(_core PRIVATE LINKER:--as-needed)
# Our warning set applies to our sources; nanobind's headers are treated as system headers.
set_target_properties(nanobind-static PROPERTIES SYSTEM ON)
nusselt_target_options(_core)
install(TARGETS _core LIBRARY DESTINATION nusselt COMPONENT python)

# The type stub nusselt/_core.pyi, generated from the built module by nanobind's stubgen.
nanobind_add_stub(_core_stub
  MODULE _core
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi
  PYTHON_PATH $<TARGET_FILE_DIR:_core>
  DEPENDS _core)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION nusselt COMPONENT python)

if(NUSSELT_PYTHON_TEST_HELPER)
  add_executable(clip_areas tests/clip_areas.cc)
  target_link_libraries(clip_areas PRIVATE nusselt::hemisphere)
  nusselt_target_options(clip_areas)
endif()
