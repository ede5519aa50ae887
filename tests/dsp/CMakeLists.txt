vdrum_add_test(dsp_tests
  SOURCES test_percussion_detector.cpp test_band_frontend.cpp test_onset_network.cpp synth_drums.cpp
  LIBS vdrum::dsp
  DEFINITIONS VDRUM_DETECTOR_MODEL_PATH="${VDRUM_DETECTOR_MODEL}" VDRUM_DSP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
