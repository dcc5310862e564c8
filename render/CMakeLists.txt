# tendril_render: OpenGL 3.3 core scene drawing through glad; never creates contexts (DESIGN.md 7).
file(GLOB_RECURSE TENDRIL_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(TENDRIL_RENDER_SOURCES)
  add_library(tendril_render STATIC ${TENDRIL_RENDER_SOURCES})
  target_link_libraries(tendril_render PUBLIC tendril_core)
else()
  add_library(tendril_render INTERFACE)
  target_link_libraries(tendril_render INTERFACE tendril_core)
endif()
