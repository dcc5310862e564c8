# The `tendril` executable: CLI, GLFW window, ImGui panels, worker threads, headless/OSMesa.
find_package(CLI11 REQUIRED)
file(GLOB TENDRIL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER TENDRIL_APP_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(tendril_app STATIC ${TENDRIL_APP_SOURCES})
target_link_libraries(tendril_app PUBLIC tendril_render tendril_core CLI11::CLI11)
add_executable(tendril main.cc)
target_link_libraries(tendril PRIVATE tendril_app)
