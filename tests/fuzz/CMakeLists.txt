# libFuzzer targets, one per parser of outside data. Configure a separate build with clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DVDRUM_FUZZ=ON
# (scripts/run-fuzzers.sh does it, and runs each target on its seeds in tests/fuzz/corpus/NAME).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VDRUM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

# vdrum_add_fuzzer(NAME SOURCES... LIBS libs...)
function(vdrum_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

vdrum_add_fuzzer(fuzz_smf_reader SOURCES fuzz_smf_reader.cpp LIBS vdrum::core)
vdrum_add_fuzzer(fuzz_osc_packet SOURCES fuzz_osc_packet.cpp LIBS vdrum::osc)
vdrum_add_fuzzer(fuzz_kit SOURCES ${PROJECT_SOURCE_DIR}/tests/animation/fuzz_kit.cpp LIBS vdrum::animation)
vdrum_add_fuzzer(fuzz_kit_solve SOURCES ${PROJECT_SOURCE_DIR}/tests/animation/fuzz_kit_solve.cpp LIBS vdrum::animation)
vdrum_add_fuzzer(fuzz_note_tsv
  SOURCES ${PROJECT_SOURCE_DIR}/tests/plugin/fuzz_note_tsv.cpp ${PROJECT_SOURCE_DIR}/plugins/transcribe/note_tsv.cpp
  LIBS vdrum::core)
target_include_directories(fuzz_note_tsv PRIVATE ${PROJECT_SOURCE_DIR}/plugins/transcribe)
vdrum_add_fuzzer(fuzz_detector_model
  SOURCES ${PROJECT_SOURCE_DIR}/tests/dsp/fuzz_detector_model.cpp ${PROJECT_SOURCE_DIR}/plugins/dsp/src/onset_network.cpp
          ${PROJECT_SOURCE_DIR}/plugins/dsp/src/model_text.cpp
  LIBS vdrum::core)
target_include_directories(fuzz_detector_model PRIVATE ${PROJECT_SOURCE_DIR}/plugins/dsp/include)
vdrum_add_fuzzer(fuzz_hit_network
  SOURCES ${PROJECT_SOURCE_DIR}/tests/plugin/fuzz_hit_network.cpp ${PROJECT_SOURCE_DIR}/plugins/dsp/src/hit_network.cpp
          ${PROJECT_SOURCE_DIR}/plugins/dsp/src/model_text.cpp
  LIBS vdrum::core)
target_include_directories(fuzz_hit_network PRIVATE ${PROJECT_SOURCE_DIR}/plugins/dsp/include ${PROJECT_SOURCE_DIR}/plugins/transcribe)
