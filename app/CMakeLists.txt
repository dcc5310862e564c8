# The `tendril` executable: CLI, GLFW window, ImGui panels, worker threads, headless/OSMesa.
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)

# ImGui OpenGL3 backend built from Debian's example source against glad (DESIGN.md 7): the
# prebuilt one in libimgui.a loads GL through libGL and fails under OSMesa. ImGui core and the
# GLFW backend come from libimgui.a.
find_file(TENDRIL_IMGUI_GL3_SOURCE imgui_impl_opengl3.cpp
          PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
add_library(tendril_imgui_gl3 STATIC ${TENDRIL_IMGUI_GL3_SOURCE})
target_compile_definitions(tendril_imgui_gl3 PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(tendril_imgui_gl3 PRIVATE -w -include glad/gl.h)
target_include_directories(tendril_imgui_gl3 SYSTEM PUBLIC /usr/include/imgui/backends)
target_link_libraries(tendril_imgui_gl3 PUBLIC tendril_glad PkgConfig::IMGUI PkgConfig::GLFW)

file(GLOB TENDRIL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER TENDRIL_APP_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(tendril_app STATIC ${TENDRIL_APP_SOURCES})
target_link_libraries(tendril_app PUBLIC tendril_render tendril_core CLI11::CLI11
                      tendril_imgui_gl3 PkgConfig::OSMESA)
add_executable(tendril main.cc)
target_link_libraries(tendril PRIVATE tendril_app tendril_alloc_counter)

# The planner worker thread and what crosses it (commands in, snapshots out): core only, no GL,
# so the threaded tests build and run under ThreadSanitizer without a display.
file(GLOB TENDRIL_WORKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/worker/*.cc)
add_library(tendril_worker STATIC ${TENDRIL_WORKER_SOURCES})
target_link_libraries(tendril_worker PUBLIC tendril_core Threads::Threads)
target_link_libraries(tendril_app PUBLIC tendril_worker)
