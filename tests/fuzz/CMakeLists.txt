# libFuzzer targets. Configure a separate build with clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DVDRUM_FUZZ=ON
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VDRUM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(VDRUM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

# vdrum_add_fuzzer(NAME SOURCE LIBS...): a fuzz target over sources that are rebuilt
# instrumented, so coverage reaches inside the library.
function(vdrum_add_fuzzer name source)
  add_executable(${name} ${source} ${ARGN})
  target_compile_options(${name} PRIVATE ${VDRUM_FUZZ_FLAGS} -g -O1)
  target_link_options(${name} PRIVATE ${VDRUM_FUZZ_FLAGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/shared/include)
endfunction()

vdrum_add_fuzzer(fuzz_smf_reader fuzz_smf_reader.cpp
  ${PROJECT_SOURCE_DIR}/shared/src/smf_reader.cpp)

pkg_check_modules(FUZZ_LIBLO REQUIRED IMPORTED_TARGET liblo)
vdrum_add_fuzzer(fuzz_osc_packet fuzz_osc_packet.cpp
  ${PROJECT_SOURCE_DIR}/shared/osc/src/osc_notes.cpp)
target_include_directories(fuzz_osc_packet PRIVATE ${PROJECT_SOURCE_DIR}/shared/osc/include)
target_link_libraries(fuzz_osc_packet PRIVATE PkgConfig::FUZZ_LIBLO)
