# vdrum::media: pictures out (PNG through stb_image_write, video through the ffmpeg CLI with the
# audio muxed), written under temporary names and renamed only when complete; audio in (libsndfile)
# and out (JACK, ALSA's default device, or none), and the clock that keeps the picture on the audio.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(JACK REQUIRED IMPORTED_TARGET jack)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
find_package(Threads REQUIRED)

add_library(vdrum_media STATIC
  src/atomic_output.cpp
  src/png_writer.cpp
  src/stb_image_write_impl.cpp
  src/video_encoder.cpp
  src/frame_reorder.cpp
  src/audio_file.cpp
  src/playback_sync.cpp
  src/audio_output.cpp
  src/jack_audio_output.cpp
  src/alsa_audio_output.cpp
)
add_library(vdrum::media ALIAS vdrum_media)
target_include_directories(vdrum_media PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdrum_media PUBLIC Threads::Threads
                      PRIVATE PkgConfig::SNDFILE PkgConfig::JACK PkgConfig::ALSA)
vdrum_warnings(vdrum_media)
# The third-party implementation file is not held to the project's warnings.
set_source_files_properties(src/stb_image_write_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
