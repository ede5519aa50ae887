#include "vdrum/live/live_session.hpp"

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "vdrum/jack_midi.hpp"
#include "vdrum/osc_receiver.hpp"

namespace vdrum::live {

LiveSession::LiveSession(const anim::Drummer& drummer, const SessionOptions& opt)
    : opt_(opt), planner_(drummer, opt.planner) {
  if (!opt_.log_path.empty()) log_ = std::make_unique<EventLog>(opt_.log_path);
  osc::OscReceiverConfig oc;
  oc.listen_address = opt_.osc_listen;
  oc.port = opt_.osc_port;
  oc.multicast_group = opt_.osc_multicast;
  osc_ = std::make_unique<osc::OscNoteReceiver>(oc);
  if (opt_.use_jack) {
    try {
      jack::JackMidiConfig jc;
      jc.client_name = opt_.jack_client;
      jc.server_name = opt_.jack_server;
      jack_ = std::make_unique<jack::JackMidiClient>(jc);
      // The picture runs the lookahead behind the input: a host that compensates latency sends early.
      jack_->set_input_playback_latency(
          static_cast<uint32_t>(std::lround(opt_.planner.lookahead_s * jack_->sample_rate())));
    } catch (const std::exception& e) {
      warning_ = std::string("no JACK (") + e.what() + "): OSC input only";
    }
  }
  picture_ = planner_.picture();
  thread_ = std::thread([this] { run(); });
}

LiveSession::~LiveSession() { stop(); }

std::shared_ptr<const LivePicture> LiveSession::picture() const {
  std::lock_guard<std::mutex> lock(picture_mutex_);
  return picture_;
}

int LiveSession::osc_port() const { return osc_->port(); }

std::string LiveSession::jack_port() const { return jack_ ? jack_->input_port_name() : std::string(); }

void LiveSession::poll_inputs(double now_s) {
  static thread_local std::vector<osc::ReceivedNote> osc_notes;
  static thread_local std::vector<jack::TimedMidi> midi;
  osc_notes.clear();
  osc_->drain(osc_notes);
  if (!osc_notes.empty()) {
    // Timetags are on the system clock; the planner works on the steady clock.
    const double system_minus_steady = osc::timetag_diff_s(0, osc::timetag_now()) - osc::steady_now_s();
    for (const osc::ReceivedNote& r : osc_notes) {
      LiveNote n;
      n.id = next_id_++;
      n.source = Source::Osc;
      n.arrival_s = r.arrival_s;
      n.due_s = r.arrival_s;
      if (r.osc.timetag != osc::kTimetagImmediately) {
        n.timetagged = true;
        n.due_s = osc::timetag_diff_s(0, r.osc.timetag) - system_minus_steady;
      }
      n.channel = r.osc.note.channel;
      n.note = r.osc.note.note;
      n.velocity = r.osc.note_off ? 0 : r.osc.note.velocity;
      n.note_off = r.osc.note_off;
      planner_.add(n, now_s);
    }
  }
  if (jack_) {
    midi.clear();
    jack_->drain_input(midi);
    for (const jack::TimedMidi& m : midi) {
      const uint8_t kind = m.bytes[0] & 0xF0;
      if (m.size < 3 || (kind != 0x90 && kind != 0x80)) {
        ++jack_other_;
        continue;
      }
      ++jack_notes_;
      LiveNote n;
      n.id = next_id_++;
      n.source = Source::Jack;
      n.arrival_s = m.time_s;
      n.due_s = m.time_s;
      n.channel = m.bytes[0] & 0x0F;
      n.note = m.bytes[1] & 0x7F;
      n.velocity = kind == 0x80 ? 0 : m.bytes[2] & 0x7F;
      n.note_off = n.velocity == 0;
      planner_.add(n, now_s);
    }
  }
}

void LiveSession::run() {
  std::vector<NoteOutcome> outcomes;
  const auto tick = std::chrono::duration<double>(opt_.tick_s);
  while (!stop_.load()) {
    const double now = osc::steady_now_s();
    poll_inputs(now);
    if (planner_.update(now)) {
      std::lock_guard<std::mutex> lock(picture_mutex_);
      picture_ = planner_.picture();
    }
    outcomes.clear();
    planner_.take_outcomes(outcomes);
    if (log_ && !outcomes.empty()) {
      for (const NoteOutcome& o : outcomes) log_->note(o);
      log_->flush();
    }
    std::this_thread::sleep_for(tick);
  }
}

SessionSummary LiveSession::stop() {
  if (stopped_) return summary_;
  stopped_ = true;
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // What arrived up to now is still accounted for.
  const double now = osc::steady_now_s();
  poll_inputs(now);
  planner_.update(now);
  planner_.finish();
  std::vector<NoteOutcome> outcomes;
  planner_.take_outcomes(outcomes);
  SessionSummary& s = summary_;
  const osc::OscDecodeStats st = osc_->stats();
  s.osc_packets = st.packets;
  s.osc_notes = st.notes;
  s.osc_rejected_malformed = st.malformed;
  s.osc_rejected_unknown_path = st.unknown_path;
  s.osc_rejected_wrong_types = st.wrong_types;
  s.osc_rejected_out_of_range = st.out_of_range;
  s.osc_rejected_not_a_note = st.not_a_note;
  s.dropped_kernel = osc_->dropped_by_kernel();
  s.dropped_queue_full = osc_->dropped_queue_full();
  s.jack_notes = jack_notes_;
  s.jack_other = jack_other_;
  s.dropped_jack = jack_ ? jack_->dropped_input() : 0;
  s.jack_xruns = jack_ ? jack_->xruns() : 0;
  s.planner = planner_.counters();
  s.frames_drawn = frames_drawn_.load();
  if (log_) {
    for (const NoteOutcome& o : outcomes) log_->note(o);
    log_->line(summary_json(s));
    log_->flush();
  }
  return s;
}

std::string LiveSession::summary_json(const SessionSummary& s) {
  nlohmann::json j;
  j["type"] = "summary";
  j["received"] = {{"osc", s.osc_notes}, {"jack", s.jack_notes}, {"total", s.osc_notes + s.jack_notes}};
  j["osc_packets"] = s.osc_packets;
  j["rejected_packets"] = {{"malformed", s.osc_rejected_malformed},   {"unknown_path", s.osc_rejected_unknown_path},
                           {"wrong_types", s.osc_rejected_wrong_types}, {"out_of_range", s.osc_rejected_out_of_range},
                           {"not_a_note", s.osc_rejected_not_a_note},   {"jack_not_a_note", s.jack_other}};
  j["dropped"] = {{"kernel", s.dropped_kernel}, {"queue_full", s.dropped_queue_full}, {"jack", s.dropped_jack}};
  j["jack_xruns"] = s.jack_xruns;
  j["logged_notes"] = s.planner.notes_in;
  j["played"] = s.planner.played;
  nlohmann::json why = nlohmann::json::object();
  for (size_t r = 1; r < s.planner.by_reason.size(); ++r) why[reason_name(static_cast<Reason>(r))] = s.planner.by_reason[r];
  j["not_played"] = why;
  j["late"] = s.planner.late;
  j["plans"] = s.planner.plans;
  j["frames_drawn"] = s.frames_drawn;
  return j.dump();
}

}  // namespace vdrum::live
