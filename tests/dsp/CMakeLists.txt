vdrum_add_test(dsp_tests
  SOURCES test_percussion_detector.cpp test_render_verifier.cpp test_band_frontend.cpp test_kick_profile.cpp test_lowpass_peak.cpp test_onset_network.cpp test_model_accuracy.cpp synth_drums.cpp
  LIBS vdrum::dsp vdrum_dsp_audio_file
  DEFINITIONS VDRUM_DETECTOR_MODEL_PATH="${VDRUM_DETECTOR_MODEL}" VDRUM_DETECTOR_OFFLINE_MODEL_PATH="${VDRUM_DETECTOR_OFFLINE_MODEL}"
              VDRUM_NOTE_VERIFIER_PATH="${VDRUM_NOTE_VERIFIER}"
              VDRUM_DSP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
              VDRUM_DSP_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# Time per hop of the front end and of each shipped model's network (bench/, not a test):
# build/bin/network_step_bench [IN.flac].
add_executable(network_step_bench ${PROJECT_SOURCE_DIR}/bench/network_step_bench.cpp synth_drums.cpp)
target_include_directories(network_step_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(network_step_bench PRIVATE vdrum::dsp vdrum_dsp_audio_file)
target_compile_definitions(network_step_bench PRIVATE VDRUM_DETECTOR_MODEL_PATH="${VDRUM_DETECTOR_MODEL}"
                           VDRUM_DETECTOR_CONFIRM_MODEL_PATH="${VDRUM_DETECTOR_CONFIRM_MODEL}"
                           VDRUM_DETECTOR_OFFLINE_MODEL_PATH="${VDRUM_DETECTOR_OFFLINE_MODEL}")
set_target_properties(network_step_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
vdrum_warnings(network_step_bench)
