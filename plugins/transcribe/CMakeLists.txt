# vdrum-transcribe: the plugin's detector, offline, sound file in, MIDI or TSV out; and a scorer.
find_package(CLI11 REQUIRED)

add_library(vdrum_transcribe_lib STATIC hit_network_frames.cpp kick_template.cpp metal_naming.cpp
            note_tsv.cpp note_verification.cpp song_pass.cpp transcriber.cpp)
target_include_directories(vdrum_transcribe_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vdrum_transcribe_lib PUBLIC vdrum::dsp vdrum_dsp_audio_file vdrum::core)
vdrum_warnings(vdrum_transcribe_lib)

add_executable(vdrum-transcribe main.cpp)
target_link_libraries(vdrum-transcribe PRIVATE vdrum_transcribe_lib CLI11::CLI11)
vdrum_warnings(vdrum-transcribe)

# The models are looked for where the build puts them (the plugin's bundle), then where
# cmake --install puts them. The offline one is the default, the plugin's one is --live, the
# confirming one gives the song pass its second opinion, the metal namer names its hi-hats and cymbals,
# the note verifier takes a second look at every note.
if(IS_ABSOLUTE "${VDRUM_LV2_INSTALL_DIR}")
  set(installed_bundle ${VDRUM_LV2_INSTALL_DIR}/percussion-detect.lv2)
else()
  set(installed_bundle ${CMAKE_INSTALL_PREFIX}/${VDRUM_LV2_INSTALL_DIR}/percussion-detect.lv2)
endif()
foreach(kind MODEL OFFLINE_MODEL CONFIRM_MODEL METAL_NAMER NOTE_VERIFIER)
  if(PERCUSSION_DETECT_${kind}_FILE_NAME)
    target_compile_definitions(vdrum-transcribe PRIVATE
      VDRUM_${kind}_BUILD_PATH="${PERCUSSION_DETECT_BUNDLE_DIR}/${PERCUSSION_DETECT_${kind}_FILE_NAME}"
      VDRUM_${kind}_INSTALL_PATH="${installed_bundle}/${PERCUSSION_DETECT_${kind}_FILE_NAME}")
  else()
    target_compile_definitions(vdrum-transcribe PRIVATE VDRUM_${kind}_BUILD_PATH="" VDRUM_${kind}_INSTALL_PATH="")
  endif()
endforeach()
if(TARGET percussion_detect_bundle)
  add_dependencies(vdrum-transcribe percussion_detect_bundle)
endif()

install(TARGETS vdrum-transcribe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
