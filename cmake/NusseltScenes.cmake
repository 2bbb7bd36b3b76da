# The shared test scenes (Cornell boxes, ...): not in the repository, but in the project's shared/
# folder beside the checkout (../shared/scenes). Tests that read them get the folder as the
# compile definition NUSSELT_SCENES_DIR.
#
# - NUSSELT_SCENES_DIR (cache path) defaults to ${PROJECT_SOURCE_DIR}/../shared/scenes.
# - When the environment variable CI is set, a missing folder is a configure error: CI must run
#   the scene tests, never skip them.
# - Elsewhere a missing folder is a configure warning, and each scene test skips (GTEST_SKIP,
#   naming the missing file; ctest lists it as skipped).
get_filename_component(_nusselt_default_scenes "${PROJECT_SOURCE_DIR}/../shared/scenes" ABSOLUTE)
set(NUSSELT_SCENES_DIR "${_nusselt_default_scenes}" CACHE PATH
    "Folder of the shared test scenes (default: ../shared/scenes beside the source tree)")
if(NOT EXISTS "${NUSSELT_SCENES_DIR}/cornell-box/CornellBox-Original.obj")
  string(CONCAT _nusselt_scenes_missing
         "NUSSELT_SCENES_DIR=${NUSSELT_SCENES_DIR} does not hold the shared test scenes "
         "(cornell-box/CornellBox-Original.obj is missing): put the project's shared/ folder "
         "beside the checkout or pass -DNUSSELT_SCENES_DIR=/path/to/scenes")
  if(DEFINED ENV{CI})
    message(FATAL_ERROR "${_nusselt_scenes_missing} (CI is set: the scene tests must run)")
  else()
    message(WARNING "${_nusselt_scenes_missing}. The scene tests will be skipped.")
  endif()
endif()
