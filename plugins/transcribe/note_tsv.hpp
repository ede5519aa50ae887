#pragma once
// Notes as tab-separated text: time_s<TAB>note<TAB>velocity[<TAB>anything...], the format
// vdrum-transcribe --tsv writes and the corpus' ground truth uses (4th column: class).
#include <string>
#include <string_view>
#include <vector>

#include "vdrum/note_event.hpp"

namespace vdrum::transcribe {

// Throws std::runtime_error naming the line of the first row it cannot read. Empty lines
// and lines starting with '#' are skipped. Notes come back in time order, on channel 10.
std::vector<NoteEvent> parse_note_tsv(std::string_view text);
std::string format_note_tsv(const std::vector<NoteEvent>& notes);

// A Standard MIDI File (its channel-10 notes) or a TSV file, told apart by content.
std::vector<NoteEvent> read_drum_notes(const std::string& path);

// Writes to a temporary file and renames it into place: never a half-written file.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace vdrum::transcribe
