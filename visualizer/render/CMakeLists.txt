# vdrum::render: draws what the animation plans (OpenGL 3.3 core through libepoxy; contexts from
# EGL surfaceless for offscreen work and GLFW for windows). No planning here: it samples and draws.
find_package(glm REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)

add_library(vdrum_render STATIC
  src/gl_context.cpp
  src/geometry.cpp
  src/scene.cpp
  src/shaders.cpp
  src/renderer.cpp
  src/floor_cover.cpp
  src/camera.cpp
  src/director.cpp
)
add_library(vdrum::render ALIAS vdrum_render)
target_include_directories(vdrum_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdrum_render PUBLIC vdrum::core vdrum::animation glm::glm
                      PUBLIC PkgConfig::GLFW PRIVATE PkgConfig::EPOXY PkgConfig::EGL)
vdrum_warnings(vdrum_render)
