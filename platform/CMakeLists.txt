# The edge to the operating system: the GLFW window and the OSMesa context (the only files that
# talk to them), the ImGui layer and PNG files (docs/ARCHITECTURE.md, Rendering).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)

# ImGui's OpenGL3 backend built from Debian's example source against glad: the prebuilt one in
# libimgui.a loads GL through libGL and fails under OSMesa. ImGui core and the GLFW backend come
# from libimgui.a.
find_file(TENDRIL_IMGUI_GL3_SOURCE imgui_impl_opengl3.cpp
          PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
add_library(tendril_imgui_gl3 STATIC ${TENDRIL_IMGUI_GL3_SOURCE})
target_compile_definitions(tendril_imgui_gl3 PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(tendril_imgui_gl3 PRIVATE -w -include glad/gl.h)
target_include_directories(tendril_imgui_gl3 SYSTEM PUBLIC /usr/include/imgui/backends)
target_link_libraries(tendril_imgui_gl3 PUBLIC tendril_glad PkgConfig::IMGUI PkgConfig::GLFW)

tendril_layer(tendril_platform STATIC DEPS tendril_render
              EXTERNAL tendril_imgui_gl3 PkgConfig::OSMESA PkgConfig::GLFW)
