# tendril_render: OpenGL 3.3 core drawing of a plain-data Scene through glad; it never creates a
# context (docs/ARCHITECTURE.md, Rendering).

# glad 2 (python3-glad) generates the GL 3.3 core loader at configure time, into the build dir.
find_program(GLAD_EXECUTABLE glad REQUIRED)
set(TENDRIL_GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
set(TENDRIL_GLAD_ARGS --api gl:core=3.3 --reproducible --out-path ${TENDRIL_GLAD_DIR} c)
if(NOT EXISTS ${TENDRIL_GLAD_DIR}/src/gl.c OR NOT "${TENDRIL_GLAD_ARGS}" STREQUAL "${TENDRIL_GLAD_STAMP}")
  message(STATUS "Generating glad: glad ${TENDRIL_GLAD_ARGS}")
  execute_process(COMMAND ${GLAD_EXECUTABLE} ${TENDRIL_GLAD_ARGS}
                  RESULT_VARIABLE glad_rc OUTPUT_QUIET ERROR_VARIABLE glad_err)
  if(NOT glad_rc EQUAL 0 OR NOT EXISTS ${TENDRIL_GLAD_DIR}/src/gl.c)
    message(FATAL_ERROR "glad failed (${glad_rc}): ${glad_err}")
  endif()
  set(TENDRIL_GLAD_STAMP "${TENDRIL_GLAD_ARGS}" CACHE INTERNAL "glad arguments of the last run")
endif()
add_library(tendril_glad STATIC ${TENDRIL_GLAD_DIR}/src/gl.c)
target_include_directories(tendril_glad SYSTEM PUBLIC ${TENDRIL_GLAD_DIR}/include)
target_compile_options(tendril_glad PRIVATE -w)  # generated code
set_target_properties(tendril_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)

tendril_layer(tendril_render STATIC DEPS tendril_base EXTERNAL tendril_glad)
target_link_libraries(tendril_render PRIVATE PkgConfig::ASSIMP)
target_compile_definitions(tendril_render PUBLIC TENDRIL_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
