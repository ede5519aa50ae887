# vdrum::osc: drum notes over OSC (decoding, receiving on UDP, sending through liblo).
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
add_library(vdrum_osc STATIC src/osc_notes.cpp src/osc_receiver.cpp src/osc_sender.cpp)
add_library(vdrum::osc ALIAS vdrum_osc)
target_include_directories(vdrum_osc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdrum_osc PUBLIC vdrum::core PkgConfig::LIBLO)
vdrum_warnings(vdrum_osc)
