// libFuzzer target for the note TSV parser (outside data: --score reads any file).
//   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DVDRUM_FUZZ=ON && cmake --build build-fuzz --target fuzz_note_tsv
//   build-fuzz/tests/bin/fuzz_note_tsv -max_total_time=60
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "note_tsv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto notes = vdrum::transcribe::parse_note_tsv(std::string_view(reinterpret_cast<const char*>(data), size));
    const auto again = vdrum::transcribe::parse_note_tsv(vdrum::transcribe::format_note_tsv(notes));
    if (again.size() != notes.size()) __builtin_trap();  // what we write, we read back
  } catch (const std::runtime_error&) {
  }
  return 0;
}
