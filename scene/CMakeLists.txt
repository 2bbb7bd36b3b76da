# nusselt::scene — the one scene model (faces, materials, camera), its readers (OBJ + MTL,
# Mitsuba XML, built-in scenes) and the exact scene preparation for queries from points.
add_library(nusselt_scene
  src/scene.cc)
add_library(nusselt::scene ALIAS nusselt_scene)
set_target_properties(nusselt_scene PROPERTIES EXPORT_NAME scene OUTPUT_NAME nusselt_scene
                                               POSITION_INDEPENDENT_CODE ON)
target_include_directories(nusselt_scene PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nusselt_scene PUBLIC nusselt::hemisphere)
target_compile_features(nusselt_scene PUBLIC cxx_std_20)
nusselt_target_options(nusselt_scene)
install(TARGETS nusselt_scene EXPORT nusselt-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nusselt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
