# The visualizer's tests: rendering offscreen under Mesa (EGL surfaceless), the video path through
# ffmpeg/ffprobe, playback sync against a simulated audio clock, and the command line's errors.
vdrum_add_test(test_render_contact SOURCES test_render_contact.cpp LIBS vdrum::render vdrum::animation LABELS render)
vdrum_add_test(test_playback_sync SOURCES test_playback_sync.cpp LIBS vdrum::media)
vdrum_add_test(test_director SOURCES test_director.cpp LIBS vdrum::render)
vdrum_add_test(test_visualizer_cli SOURCES test_visualizer_cli.cpp LIBS vdrum::core vdrum::media
  DEFINITIONS VDRUM_VISUALIZER="$<TARGET_FILE:vdrum-visualizer>" VDRUM_EXAMPLE_MIDI="${PROJECT_SOURCE_DIR}/examples/groove.drums.mid"
  LABELS render)
add_dependencies(test_visualizer_cli vdrum-visualizer)
