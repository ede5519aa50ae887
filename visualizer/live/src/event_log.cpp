#include "vdrum/live/event_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace vdrum::live {

std::string outcome_json(const NoteOutcome& o) {
  nlohmann::json j;
  j["type"] = "note";
  j["id"] = o.in.id;
  j["arrival_s"] = o.in.arrival_s;
  j["source"] = source_name(o.in.source);
  j["channel"] = o.in.channel + 1;  // as musicians count: 1..16
  j["note"] = o.in.note;
  j["velocity"] = o.in.velocity;
  if (o.in.timetagged) j["timetag_s"] = o.in.due_s;  // the timetag on the steady clock
  j["event"] = o.has_event ? nlohmann::json(std::string(drum_event_name(o.event))) : nlohmann::json(nullptr);
  if (o.reason == Reason::None) {
    j["limb"] = std::string(anim::limb_name(static_cast<anim::Limb>(o.limb)));
    j["contact_s"] = o.contact_s;
    j["delay_s"] = o.contact_s - o.in.arrival_s;
    if (o.late) j["late"] = true;
  } else {
    j["limb"] = nullptr;
    j["reason"] = reason_name(o.reason);
    if (o.contact_s > 0.0) j["contact_s"] = o.contact_s;
  }
  return j.dump();
}

EventLog::EventLog(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot write the event log " + path + ": " + std::strerror(errno));
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

EventLog::~EventLog() {
  if (f_) std::fclose(f_);
}

void EventLog::note(const NoteOutcome& o) { line(outcome_json(o)); }

void EventLog::line(const std::string& json) {
  std::fputs(json.c_str(), f_);
  std::fputc('\n', f_);
}

void EventLog::flush() { std::fflush(f_); }

}  // namespace vdrum::live
