#include "note_tsv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "vdrum/smf.hpp"

namespace vdrum::transcribe {
namespace {

std::string_view next_field(std::string_view& line) {
  const size_t tab = line.find_first_of("\t ");
  std::string_view field = line.substr(0, tab);
  line = tab == std::string_view::npos ? std::string_view{} : line.substr(tab + 1);
  while (!line.empty() && (line.front() == '\t' || line.front() == ' ')) line.remove_prefix(1);
  return field;
}

template <typename T>
bool parse_number(std::string_view s, T& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

}  // namespace

std::vector<NoteEvent> parse_note_tsv(std::string_view text) {
  std::vector<NoteEvent> notes;
  size_t line_no = 0;
  while (!text.empty()) {
    const size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    double time_s = 0;
    int note = 0, velocity = 0;
    const std::string_view t = next_field(line), n = next_field(line), v = next_field(line);
    if (!parse_number(t, time_s) || !std::isfinite(time_s) || time_s < 0 || !parse_number(n, note) || note < 0 ||
        note > 127 || (!v.empty() && (!parse_number(v, velocity) || velocity < 0 || velocity > 127)))
      throw std::runtime_error("line " + std::to_string(line_no) + ": expected time_s<TAB>note<TAB>velocity");
    NoteEvent e;
    e.time_s = time_s;
    e.note = uint8_t(note);
    e.velocity = uint8_t(v.empty() ? 100 : std::max(velocity, 1));
    notes.push_back(e);
  }
  std::stable_sort(notes.begin(), notes.end(), [](const NoteEvent& a, const NoteEvent& b) { return a.time_s < b.time_s; });
  return notes;
}

std::string format_note_tsv(const std::vector<NoteEvent>& notes) {
  std::string out;
  char line[64];
  for (const NoteEvent& e : notes) {
    std::snprintf(line, sizeof line, "%.6f\t%d\t%d\n", e.time_s, e.note, e.velocity);
    out += line;
  }
  return out;
}

std::vector<NoteEvent> read_drum_notes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  try {
    if (text.compare(0, 4, "MThd") == 0) {
      const MidiSong song = parse_smf(reinterpret_cast<const uint8_t*>(text.data()), text.size());
      return notes_on_channel(song.notes, kGmDrumChannel);
    }
    return parse_note_tsv(text);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f.flush()) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": cannot write");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write");
  }
}

}  // namespace vdrum::transcribe
