# Tests of vdrum::animation and the vdrum-visualizer export subcommand.
find_package(TinyGLTF REQUIRED)
set(VDRUM_OPENMSX_DIR "/usr/share/games/openttd/baseset/openmsx" CACHE PATH
    "Debian openttd-openmsx MIDI songs, used by the animation tests (skipped when absent)")

vdrum_add_test(test_animation
  SOURCES test_kit_files.cpp test_planning.cpp test_songs.cpp test_export.cpp
  LIBS vdrum::animation TinyGLTF::TinyGLTF
  DEFINITIONS VDRUM_OPENMSX_DIR="${VDRUM_OPENMSX_DIR}"
  LABELS animation)

# The command line: a real export, and bad input answered with one line and a non-zero exit.
set(song "${VDRUM_OPENMSX_DIR}/tttheme2.mid")
set(out "${CMAKE_CURRENT_BINARY_DIR}/export")
file(MAKE_DIRECTORY ${out})
add_test(NAME animation.cli.export_glb COMMAND vdrum-visualizer export ${song} -o ${out}/song.glb -q)
add_test(NAME animation.cli.export_bvh COMMAND vdrum-visualizer export ${song} -o ${out}/song.bvh -q)
add_test(NAME animation.cli.export_left_handed
         COMMAND vdrum-visualizer export ${song} -o ${out}/left.glb --kit ${PROJECT_SOURCE_DIR}/data/kits/left_handed.toml -q)
function(animation_cli_error name)
  add_test(NAME animation.cli.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:vdrum-visualizer>;${ARGN}"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
  set_tests_properties(animation.cli.${name} PROPERTIES LABELS animation)
endfunction()
animation_cli_error(bad_midi export ${PROJECT_SOURCE_DIR}/data/kits/default.toml -o ${out}/x.glb)
animation_cli_error(bad_extension export ${song} -o ${out}/x.obj)
animation_cli_error(bad_kit export ${song} -o ${out}/x.glb --kit ${song})
animation_cli_error(unwritable export ${song} -o /nonexistent-dir/x.glb)
animation_cli_error(unknown_option export ${song} -o ${out}/x.glb --frobnicate)
set_tests_properties(animation.cli.export_glb animation.cli.export_bvh animation.cli.export_left_handed
  PROPERTIES LABELS animation FIXTURES_SETUP animation_glb)

# The Khronos glTF validator (npm: gltf-validator) on the exported files. CI installs it with
#   npm install --no-save --prefix <repo> gltf-validator
# (or point VDRUM_NODE_MODULES at any node_modules holding it).
set(VDRUM_NODE_MODULES "${PROJECT_SOURCE_DIR}/node_modules" CACHE PATH "node_modules directory with gltf-validator")
find_program(VDRUM_NODE node nodejs)
foreach(f song.glb left.glb)
  if(VDRUM_NODE)
    add_test(NAME animation.gltf_validator.${f} COMMAND ${VDRUM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_gltf.js ${out}/${f})
    set_tests_properties(animation.gltf_validator.${f} PROPERTIES ENVIRONMENT "NODE_PATH=${VDRUM_NODE_MODULES}"
      SKIP_RETURN_CODE 77 FIXTURES_REQUIRED animation_glb LABELS animation)
  else()
    add_test(NAME animation.gltf_validator.${f} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: node not found")
    set_tests_properties(animation.gltf_validator.${f} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED" LABELS animation)
  endif()
endforeach()

# fuzz_kit.cpp and fuzz_kit_solve.cpp (libFuzzer entries: the kit and pose parsers, and the IK on what parses) are built by tests/fuzz/ with -DVDRUM_FUZZ=ON.

# Planning time: a benchmark target, not a test (run build/bin/animation_plan_bench).
add_executable(animation_plan_bench ${PROJECT_SOURCE_DIR}/bench/animation_plan_bench.cpp)
target_link_libraries(animation_plan_bench PRIVATE vdrum::animation)
vdrum_warnings(animation_plan_bench)

# How the hands share fast passages (same-hand strokes under 80 ms) on given songs: a statistic,
# not a test (run build/bin/animation_hand_stats [--kit FILE] /usr/share/games/openttd/baseset/openmsx/*.mid).
add_executable(animation_hand_stats ${PROJECT_SOURCE_DIR}/bench/animation_hand_stats.cpp)
target_link_libraries(animation_hand_stats PRIVATE vdrum::animation)
vdrum_warnings(animation_hand_stats)
