# ui/: the ImGui mission console (panels, plot widget) and its two platforms: a GLFW window and
# OSMesa off-screen rendering. Depends on sim/ and control/ only.

# Debian's libimgui-dev: the library (its pkg-config file pulls in stb, which also writes our
# PNGs) and the platform/renderer backends as sources, compiled here. The OpenGL3 backend's own
# loader looks for functions in libGL only; built with a custom loader it draws through the
# table ui/platform/gl.cpp fills from whichever context is current (GLFW or OSMesa).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
set(SHOAL_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Dear ImGui backend sources (Debian: libimgui-dev)")
find_path(SHOAL_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui REQUIRED)

add_library(shoal_imgui_backends STATIC
  ${SHOAL_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${SHOAL_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(shoal_imgui_backends SYSTEM PUBLIC ${SHOAL_IMGUI_INCLUDE} ${SHOAL_IMGUI_INCLUDE}/backends)
target_compile_definitions(shoal_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
set_source_files_properties(${SHOAL_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp PROPERTIES
  COMPILE_OPTIONS "-include;${SHOAL_IMGUI_INCLUDE}/backends/imgui_impl_opengl3_loader.h")
set_target_properties(shoal_imgui_backends PROPERTIES UNITY_BUILD OFF)
target_link_libraries(shoal_imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::GLFW3)

# The web console's frames are JPEG (Debian: libturbojpeg0-dev).
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)

file(GLOB SHOAL_UI_SOURCES CONFIGURE_DEPENDS *.cpp panels/*.cpp platform/*.cpp view3d/*.cpp)
add_library(shoal_ui STATIC ${SHOAL_UI_SOURCES})
# The three files that include an OpenGL header each compile alone: OSMesa's GL/osmesa.h, GLFW's
# and the backend loader's declarations of the same functions clash in one translation unit.
set_source_files_properties(platform/gl.cpp platform/offscreen.cpp platform/window.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(shoal_ui PUBLIC shoal_sim shoal_imgui_backends PkgConfig::TURBOJPEG ${CMAKE_DL_LIBS})
target_compile_options(shoal_ui PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal_ui)
