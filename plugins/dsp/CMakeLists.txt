# vdrum::dsp: the percussion detector engine (front end, network, peak picking). No I/O
# in the engine except load_model(); the tools read sound files for training and tests.
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)

add_library(vdrum_dsp STATIC
  src/band_frontend.cpp
  src/hit_network.cpp
  src/kick_profile.cpp
  src/metal_verdict.cpp
  src/model_text.cpp
  src/onset_network.cpp
  src/percussion_detector.cpp
)
add_library(vdrum::dsp ALIAS vdrum_dsp)
target_include_directories(vdrum_dsp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdrum_dsp PUBLIC vdrum::core PRIVATE PkgConfig::FFTW3F)
set_target_properties(vdrum_dsp PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The inner loops are plain axpy loops: let the compiler vectorise them in every build type.
target_compile_options(vdrum_dsp PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-O3>)
vdrum_warnings(vdrum_dsp)

# The shipped model, installed by the plugin bundle and vdrum-transcribe. Empty while no
# model is trained yet: the detector then runs its band-flux baseline.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/onset_net.txt)
  set(VDRUM_DETECTOR_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/model/onset_net.txt CACHE INTERNAL "detector model file")
else()
  set(VDRUM_DETECTOR_MODEL "" CACHE INTERNAL "detector model file")
endif()
# The offline model (vdrum-transcribe's default): more look-ahead than the plugin's latency allows.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/onset_net_offline.txt)
  set(VDRUM_DETECTOR_OFFLINE_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/model/onset_net_offline.txt CACHE INTERNAL "offline detector model file")
else()
  set(VDRUM_DETECTOR_OFFLINE_MODEL "" CACHE INTERNAL "offline detector model file")
endif()
# The second opinion's model (Render's and vdrum-transcribe's song pass's); without it, the live model.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/onset_net_confirm.txt)
  set(VDRUM_DETECTOR_CONFIRM_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/model/onset_net_confirm.txt CACHE INTERNAL "second opinion model file")
else()
  set(VDRUM_DETECTOR_CONFIRM_MODEL "" CACHE INTERNAL "second opinion model file")
endif()

# vdrum-transcribe's metal namer (its song pass's hi-hats and cymbals); without it, the detector's names.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/metal_namer.txt)
  set(VDRUM_METAL_NAMER ${CMAKE_CURRENT_SOURCE_DIR}/model/metal_namer.txt CACHE INTERNAL "metal namer file")
else()
  set(VDRUM_METAL_NAMER "" CACHE INTERNAL "metal namer file")
endif()
# vdrum-transcribe's note verifier (a second look at every note); without it, every note stays.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/note_verifier.txt)
  set(VDRUM_NOTE_VERIFIER ${CMAKE_CURRENT_SOURCE_DIR}/model/note_verifier.txt CACHE INTERNAL "note verifier file")
else()
  set(VDRUM_NOTE_VERIFIER "" CACHE INTERNAL "note verifier file")
endif()

# Tools: features for training (the same code as the plugin), and a file-to-TSV driver.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
add_library(vdrum_dsp_audio_file STATIC tools/audio_file.cpp)
target_link_libraries(vdrum_dsp_audio_file PUBLIC PkgConfig::SNDFILE)
target_include_directories(vdrum_dsp_audio_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
vdrum_warnings(vdrum_dsp_audio_file)
foreach(tool vdrum-dsp-features vdrum-dsp-run)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE vdrum::dsp vdrum_dsp_audio_file)
  vdrum_warnings(${tool})
endforeach()
