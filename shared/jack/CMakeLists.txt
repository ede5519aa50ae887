# vdrum::jack: JACK MIDI in and out, real-time safe (lock-free rings between threads).
pkg_check_modules(JACK REQUIRED IMPORTED_TARGET jack)
add_library(vdrum_jack STATIC src/jack_midi.cpp)
add_library(vdrum::jack ALIAS vdrum_jack)
target_include_directories(vdrum_jack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdrum_jack PUBLIC PkgConfig::JACK)
vdrum_warnings(vdrum_jack)
