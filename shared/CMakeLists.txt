# vdrum::core: what both halves share. It depends on nothing in plugins/ or visualizer/.
add_library(vdrum_core STATIC
  src/gm_drums.cpp
  src/smf_reader.cpp
  src/smf_writer.cpp
  src/onset_score.cpp
)
add_library(vdrum::core ALIAS vdrum_core)
target_include_directories(vdrum_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(vdrum_core PUBLIC cxx_std_20)
vdrum_warnings(vdrum_core)
add_subdirectory(osc)
add_subdirectory(jack)
add_subdirectory(animation)
