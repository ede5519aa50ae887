# vdrum-transcribe: the plugin's detector, offline, sound file in, MIDI or TSV out; and a scorer.
find_package(CLI11 REQUIRED)

add_library(vdrum_transcribe_lib STATIC note_tsv.cpp transcriber.cpp)
target_include_directories(vdrum_transcribe_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vdrum_transcribe_lib PUBLIC vdrum::dsp vdrum_dsp_audio_file vdrum::core)
vdrum_warnings(vdrum_transcribe_lib)

add_executable(vdrum-transcribe main.cpp)
target_link_libraries(vdrum-transcribe PRIVATE vdrum_transcribe_lib CLI11::CLI11)
vdrum_warnings(vdrum-transcribe)

# The model is looked for where the build puts it, then where cmake --install puts it.
if(PERCUSSION_DETECT_MODEL_FILE_NAME)
  set(model_build_path ${PERCUSSION_DETECT_BUNDLE_DIR}/${PERCUSSION_DETECT_MODEL_FILE_NAME})
  if(IS_ABSOLUTE "${VDRUM_LV2_INSTALL_DIR}")
    set(model_install_path ${VDRUM_LV2_INSTALL_DIR}/percussion-detect.lv2/${PERCUSSION_DETECT_MODEL_FILE_NAME})
  else()
    set(model_install_path ${CMAKE_INSTALL_PREFIX}/${VDRUM_LV2_INSTALL_DIR}/percussion-detect.lv2/${PERCUSSION_DETECT_MODEL_FILE_NAME})
  endif()
  target_compile_definitions(vdrum-transcribe PRIVATE
    VDRUM_MODEL_BUILD_PATH="${model_build_path}" VDRUM_MODEL_INSTALL_PATH="${model_install_path}")
  add_dependencies(vdrum-transcribe percussion_detect_bundle)
endif()

install(TARGETS vdrum-transcribe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
