vdrum_add_test(dsp_tests
  SOURCES test_percussion_detector.cpp test_band_frontend.cpp test_kick_profile.cpp test_lowpass_peak.cpp test_onset_network.cpp test_model_accuracy.cpp synth_drums.cpp
  LIBS vdrum::dsp vdrum_dsp_audio_file
  DEFINITIONS VDRUM_DETECTOR_MODEL_PATH="${VDRUM_DETECTOR_MODEL}" VDRUM_DETECTOR_OFFLINE_MODEL_PATH="${VDRUM_DETECTOR_OFFLINE_MODEL}"
              VDRUM_DSP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
              VDRUM_DSP_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
