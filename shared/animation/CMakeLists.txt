# vdrum::animation: the drummer's brain (kit model, hand assignment, strokes, sampling, export).
# Pure computation and file I/O: no OpenGL, no recogniser code.
find_package(glm REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(TinyGLTF REQUIRED)

add_library(vdrum_animation STATIC
  src/skeleton.cpp
  src/kit.cpp
  src/poses.cpp
  src/ik.cpp
  src/collision.cpp
  src/events.cpp
  src/hand_assign.cpp
  src/motion.cpp
  src/animation.cpp
  src/gltf_export.cpp
  src/bvh_export.cpp
  src/mesh.cpp
)
add_library(vdrum::animation ALIAS vdrum_animation)
target_include_directories(vdrum_animation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdrum_animation PUBLIC vdrum::core glm::glm PRIVATE tomlplusplus::tomlplusplus TinyGLTF::TinyGLTF)
# The shipped kits and pose sets, found relative to the executable or here (a build tree).
target_compile_definitions(vdrum_animation PRIVATE
  VDRUM_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  VDRUM_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vdrum")
vdrum_warnings(vdrum_animation)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/kits ${PROJECT_SOURCE_DIR}/data/poses
        DESTINATION ${CMAKE_INSTALL_DATADIR}/vdrum)
