# The `tendril` executable: CLI, GLFW window, ImGui panels, worker threads, headless/OSMesa.
find_package(CLI11 REQUIRED)
file(GLOB TENDRIL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER TENDRIL_APP_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(tendril_app STATIC ${TENDRIL_APP_SOURCES})
target_link_libraries(tendril_app PUBLIC tendril_render tendril_core CLI11::CLI11)
add_executable(tendril main.cc)
target_link_libraries(tendril PRIVATE tendril_app)

# The planner worker thread and what crosses it (commands in, snapshots out): core only, no GL,
# so the threaded tests build and run under ThreadSanitizer without a display.
file(GLOB TENDRIL_WORKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/worker/*.cc)
add_library(tendril_worker STATIC ${TENDRIL_WORKER_SOURCES})
target_link_libraries(tendril_worker PUBLIC tendril_core Threads::Threads)
target_link_libraries(tendril_app PUBLIC tendril_worker)
