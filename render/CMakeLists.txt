# egompc_render: offscreen GL contexts, the GL loader, plot primitives on a canvas (ImGui draw lists,
# or PDF through Cairo and SVG), views, frame and video writers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)   # Debian's libimgui-dev (-limgui -lstb)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # Debian's libcairo2-dev: PDF figures
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)   # Debian's libpng-dev: PNG frames (render/image.cpp)

# Dear ImGui's OpenGL3 backend, compiled from the source Debian ships, with our loader: the copy
# inside libimgui.a uses ImGui's own loader, which binds to libGL and fails under OSMesa.
set(IMGUI_OPENGL3_SOURCE /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp)
if(NOT EXISTS ${IMGUI_OPENGL3_SOURCE})
  message(FATAL_ERROR "${IMGUI_OPENGL3_SOURCE} not found: install libimgui-dev (Debian 12)")
endif()
add_library(egompc_imgui_opengl3 STATIC ${IMGUI_OPENGL3_SOURCE})
target_compile_definitions(egompc_imgui_opengl3 PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(egompc_imgui_opengl3 PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/gl_api.hpp -w)
target_include_directories(egompc_imgui_opengl3 PRIVATE ${PROJECT_SOURCE_DIR} /usr/include/imgui/backends)
target_link_libraries(egompc_imgui_opengl3 PUBLIC PkgConfig::IMGUI)
set_target_properties(egompc_imgui_opengl3 PROPERTIES EXPORT_NAME imgui_opengl3 POSITION_INDEPENDENT_CODE ON)

add_library(egompc_render STATIC
  canvas.cpp
  charts.cpp
  contours.cpp
  gl_api.cpp
  export.cpp
  frame.cpp
  gl_context.cpp
  image.cpp
  layout.cpp
  linking.cpp
  plot.cpp
  renderer.cpp
  slices.cpp
  video.cpp
  views.cpp
  figure_views.cpp
  map_parts.cpp
)
add_library(egompc::render ALIAS egompc_render)
set_target_properties(egompc_render PROPERTIES EXPORT_NAME render)
target_include_directories(egompc_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/egompc> /usr/include/imgui)
target_link_libraries(egompc_render PUBLIC egompc_engine egompc_imgui_opengl3 PkgConfig::IMGUI
                      PRIVATE $<BUILD_INTERFACE:egompc_flags> PkgConfig::OSMESA PkgConfig::EGL PkgConfig::CAIRO PkgConfig::PNG)
