# The visualizer's tests: rendering offscreen under Mesa (EGL surfaceless), the video path through
# ffmpeg/ffprobe, playback sync against a simulated audio clock, and the command line's errors.
vdrum_add_test(test_render_contact SOURCES test_render_contact.cpp LIBS vdrum::render vdrum::animation LABELS render)
vdrum_add_test(test_playback_sync SOURCES test_playback_sync.cpp LIBS vdrum::media)
vdrum_add_test(test_frame_reorder SOURCES test_frame_reorder.cpp LIBS vdrum::media)
vdrum_add_test(test_director SOURCES test_director.cpp LIBS vdrum::render)
vdrum_add_test(test_visualizer_cli SOURCES test_visualizer_cli.cpp LIBS vdrum::core vdrum::media
  DEFINITIONS VDRUM_VISUALIZER="$<TARGET_FILE:vdrum-visualizer>" VDRUM_EXAMPLE_MIDI="${PROJECT_SOURCE_DIR}/examples/groove.drums.mid"
  LABELS render)
add_dependencies(test_visualizer_cli vdrum-visualizer)
# The play path's audio on a real JACK server (dummy driver), started by the `jackd` fixture.
pkg_check_modules(VDRUM_TEST_JACK REQUIRED IMPORTED_TARGET jack)
vdrum_add_test(test_jack_playback SOURCES test_jack_playback.cpp LIBS vdrum::media PkgConfig::VDRUM_TEST_JACK LABELS jack
  DEFINITIONS VDRUM_VISUALIZER="$<TARGET_FILE:vdrum-visualizer>" VDRUM_EXAMPLE_MIDI="${PROJECT_SOURCE_DIR}/examples/groove.drums.mid")
add_dependencies(test_jack_playback vdrum-visualizer)
vdrum_tests_require(test_jack_playback jackd ENVIRONMENT JACK_DEFAULT_SERVER=${VDRUM_TEST_JACK_SERVER} JACK_NO_START_SERVER=1 VDRUM_TEST_JACK_SERVER_NAME=${VDRUM_TEST_JACK_SERVER})
pkg_check_modules(VDRUM_TEST_EPOXY REQUIRED IMPORTED_TARGET epoxy)
# Where a rendered frame's time goes (bench/, not a test): build/bin/render_stage_bench.
add_executable(render_stage_bench ${PROJECT_SOURCE_DIR}/bench/render_stage_bench.cpp)
target_link_libraries(render_stage_bench PRIVATE vdrum::render vdrum::animation PkgConfig::VDRUM_TEST_EPOXY)
target_compile_definitions(render_stage_bench PRIVATE VDRUM_EXAMPLE_MIDI="${PROJECT_SOURCE_DIR}/examples/groove.drums.mid")
set_target_properties(render_stage_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
vdrum_warnings(render_stage_bench)
# JACK transport is one per server: the cases that move it must not run at the same time.
set(_transport_lock ${CMAKE_CURRENT_BINARY_DIR}/test_jack_playback_transport_lock.cmake)
# The player under Xvfb runs alone: its CPU would make the timing of other JACK tests (live e2e) miss.
file(WRITE ${_transport_lock} "foreach(t IN LISTS test_jack_playback_TESTS)\n  if(t MATCHES \"transport\")\n    set_tests_properties(\${t} PROPERTIES RESOURCE_LOCK vdrum_jack_transport)\n  endif()\n  if(t MATCHES \"play --transport\")\n    set_tests_properties(\${t} PROPERTIES RUN_SERIAL TRUE)\n  endif()\nendforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_transport_lock})
