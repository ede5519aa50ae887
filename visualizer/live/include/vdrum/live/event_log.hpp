#pragma once
// --log-events FILE: one JSON line per note received (what became of it), and a summary line
// with every counter when the program stops, so that nothing is lost unaccounted.
#include <cstdio>
#include <string>

#include "vdrum/live/live_planner.hpp"

namespace vdrum::live {

class EventLog {
 public:
  explicit EventLog(const std::string& path);  // throws std::runtime_error (one line) if it cannot be written
  ~EventLog();
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;
  void note(const NoteOutcome& o);
  void line(const std::string& json);  // a ready-made JSON object (the summary)
  void flush();

 private:
  std::FILE* f_ = nullptr;
};

// The JSON object of one outcome (also used by tests).
std::string outcome_json(const NoteOutcome& o);

}  // namespace vdrum::live
