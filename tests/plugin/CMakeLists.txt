# Tests of percussion-detect.lv2 (loaded from the built bundle through lilv, as a host does)
# and of vdrum-transcribe (the built executable). The material is rendered at test time
# with fluidsynth (CTest fixture vdrum_rendered_pattern).
if(NOT TARGET percussion_detect OR NOT TARGET vdrum-transcribe)
  return()
endif()
pkg_check_modules(LILV REQUIRED IMPORTED_TARGET lilv-0)
find_program(FLUIDSYNTH_EXE fluidsynth REQUIRED)
find_program(LV2_VALIDATE_EXE lv2_validate)

set(material_dir ${CMAKE_CURRENT_BINARY_DIR}/material)
set(soundfonts "FluidR3=/usr/share/sounds/sf2/FluidR3_GM.sf2;TimGM6mb=/usr/share/sounds/sf2/TimGM6mb.sf2")

add_executable(make_test_pattern make_test_pattern.cpp)
target_link_libraries(make_test_pattern PRIVATE vdrum::core)
set_target_properties(make_test_pattern PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bin)
vdrum_warnings(make_test_pattern)

add_test(NAME plugin.render_pattern
  COMMAND ${CMAKE_COMMAND} -DMAKER=$<TARGET_FILE:make_test_pattern> -DFLUIDSYNTH=${FLUIDSYNTH_EXE}
          -DOUT=${material_dir} "-DSOUNDFONTS=${soundfonts}" -P ${CMAKE_CURRENT_SOURCE_DIR}/render_pattern.cmake)
set_tests_properties(plugin.render_pattern PROPERTIES FIXTURES_SETUP vdrum_rendered_pattern)

add_library(vdrum_lv2_test_host STATIC lv2_test_host.cpp alloc_counter.cpp)
target_link_libraries(vdrum_lv2_test_host PUBLIC PkgConfig::LILV ${CMAKE_DL_LIBS})
target_compile_definitions(vdrum_lv2_test_host PRIVATE
  VDRUM_TEST_LV2_PATH="${VDRUM_LV2_BUILD_DIR}"
  VDRUM_TEST_PLUGIN_URI="https://github.com/vdrum/vdrum/lv2/percussion-detect")
vdrum_warnings(vdrum_lv2_test_host)

set(common_defs VDRUM_TEST_MATERIAL_DIR="${material_dir}")
vdrum_add_test(plugin_percussion_detect
  SOURCES test_percussion_detect_lv2.cpp
  LIBS vdrum_lv2_test_host vdrum_transcribe_lib
  DEFINITIONS ${common_defs}
  LABELS plugin)
vdrum_add_test(plugin_transcribe_cli
  SOURCES test_transcribe_cli.cpp
  LIBS vdrum_lv2_test_host vdrum_transcribe_lib
  DEFINITIONS ${common_defs} VDRUM_TRANSCRIBE_EXE="$<TARGET_FILE:vdrum-transcribe>"
              VDRUM_METAL_NAMER_PATH="${VDRUM_METAL_NAMER}" VDRUM_NOTE_VERIFIER_PATH="${VDRUM_NOTE_VERIFIER}"
  LABELS plugin)
vdrum_add_test(transcribe_song_pass
  SOURCES test_song_pass.cpp
  LIBS vdrum_transcribe_lib
  LABELS plugin)
vdrum_add_test(transcribe_kick_template
  SOURCES test_kick_template.cpp
  LIBS vdrum_transcribe_lib
  LABELS plugin)
vdrum_add_test(transcribe_note_verifier
  SOURCES test_note_verifier.cpp
  LIBS vdrum_transcribe_lib
  LABELS plugin)
vdrum_add_test(transcribe_metal_namer
  SOURCES test_metal_namer.cpp
  LIBS vdrum_transcribe_lib
  DEFINITIONS VDRUM_PLUGIN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LABELS plugin)
target_include_directories(transcribe_kick_template PRIVATE ${CMAKE_SOURCE_DIR}/tests/dsp)  # synth_kick.hpp
target_include_directories(plugin_transcribe_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/dsp)  # detector_run.hpp
# The tests load what the build made: the bundle and the executable must exist first.
add_dependencies(plugin_percussion_detect percussion_detect make_test_pattern)
add_dependencies(plugin_transcribe_cli percussion_detect vdrum-transcribe make_test_pattern)

# Every test case of both needs the rendered material.
vdrum_tests_require(plugin_percussion_detect vdrum_rendered_pattern)
vdrum_tests_require(plugin_transcribe_cli vdrum_rendered_pattern)

if(LV2_VALIDATE_EXE)
  add_test(NAME plugin.lv2_validate
    COMMAND ${CMAKE_COMMAND} -DVALIDATE=${LV2_VALIDATE_EXE} -DBUNDLE=${PERCUSSION_DETECT_BUNDLE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/lv2_validate.cmake)
  set_tests_properties(plugin.lv2_validate PROPERTIES LABELS plugin)
endif()

# Optional: jalv (a real host) on a private dummy JACK server.
find_program(JALV_EXE jalv)
find_program(JACKD_EXE jackd)
if(JALV_EXE AND JACKD_EXE)
  add_test(NAME plugin.jalv_instantiates
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/jalv_smoke.sh ${VDRUM_LV2_BUILD_DIR} https://github.com/vdrum/vdrum/lv2/percussion-detect)
  set_tests_properties(plugin.jalv_instantiates PROPERTIES LABELS plugin RESOURCE_LOCK jack TIMEOUT 60)
endif()

