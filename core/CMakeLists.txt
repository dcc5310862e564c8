# tendril_core: kinematics, planner, plants, scenarios, config, protocols. No GL (DESIGN.md 1).
file(GLOB_RECURSE TENDRIL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER TENDRIL_CORE_SOURCES EXCLUDE REGEX ".*/alloc_counter\\.cc$")
add_library(tendril_core STATIC ${TENDRIL_CORE_SOURCES})
target_include_directories(tendril_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tendril_core PUBLIC Eigen3::Eigen yaml-cpp Threads::Threads)
target_compile_definitions(tendril_core PUBLIC
  TENDRIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TENDRIL_VERSION="${PROJECT_VERSION}")

# Counting global operator new/delete (core/alloc_counter.h), for the tendril binary's bench and
# the core tests: an object library, so that the replacements are always linked in.
add_library(tendril_alloc_counter OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/alloc_counter.cc)
target_include_directories(tendril_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR})
